#pragma once
/// \file BallStore: the balls of a simulation as a structure of arrays with stable ids.
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/vec3.hpp"

namespace crushlab {

/// Bit flags of the degrees of freedom whose velocity is prescribed (held, not integrated).
enum FixedDof : std::uint8_t {
    kFixVelocityX = 1 << 0,
    kFixVelocityY = 1 << 1,
    kFixVelocityZ = 1 << 2,
    kFixSpinX = 1 << 3,
    kFixSpinY = 1 << 4,
    kFixSpinZ = 1 << 5,
};

/// An exact rigid rotation imposed on a ball: x(t) = p + R(Ω·(t − t0))·(x0 − p), spin Ω.
struct RigidRotation {
    Vec3 axis;              ///< unit rotation axis
    Vec3 point_m;           ///< a point p on the axis [m]
    double rate_rad_per_s;  ///< angular rate Ω about axis [rad/s], right-handed
    Vec3 start_position_m;  ///< x0, the ball's position at start_time_s [m]
    double start_time_s;    ///< t0 [s]
};

/// What is needed to add one ball.
struct BallSpec {
    std::uint64_t id = 0;              ///< stable id, unique in the store
    Vec3 position_m;                   ///< centre [m]
    double radius_m = 0.0;             ///< radius [m] > 0
    double density_kg_per_m3 = 0.0;    ///< density [kg/m³] > 0
    Vec3 velocity_m_per_s;             ///< initial velocity [m/s]
    Vec3 spin_rad_per_s;               ///< initial angular velocity [rad/s]
    std::uint8_t fixed = 0;            ///< FixedDof flags; a fixed component keeps its given value
    std::optional<RigidRotation> rotation;  ///< exact rigid rotation (overrides integration)
    Vec3 applied_force_n;              ///< constant external force [N]
    Vec3 applied_moment_n_m;           ///< constant external moment [N·m]
};

/// Balls as contiguous arrays, indexed 0..size()-1. Ids are stable and independent of the index.
/// Mass and inertia are those of a solid sphere (m = ρ·4/3·πR³, I = 0.4·m·R²).
class BallStore {
public:
    /// Adds a ball and returns its index. Throws std::invalid_argument on a duplicate id or a
    /// non-positive radius or density (the input layer validates user data before this).
    std::size_t add(const BallSpec& spec);

    std::size_t size() const { return id.size(); }
    /// Index of the ball with this id, if present.
    std::optional<std::size_t> index_of(std::uint64_t ball_id) const;
    /// Indices sorted by id: the canonical order of every per-ball loop whose order matters.
    const std::vector<std::uint32_t>& by_id() const { return by_id_; }

    /// Attaches (or replaces) an exact rigid rotation on ball i starting from its current pose at time t0.
    void set_rigid_rotation(std::size_t i, const Vec3& axis, const Vec3& point_m, double rate_rad_per_s,
                            double t0_s);
    /// Index into rotations of ball i's rigid rotation, or -1.
    std::int32_t rotation_slot(std::size_t i) const { return rotation_slot_[i]; }
    /// Sets a new radius and recomputes mass and inertia from the density.
    void set_radius(std::size_t i, double radius_m);
    /// Sets a new density and recomputes mass and inertia.
    void set_density(std::size_t i, double density_kg_per_m3);

    std::vector<std::uint64_t> id;       ///< stable ids
    std::vector<Vec3> position;          ///< centre [m]
    std::vector<Vec3> velocity;          ///< [m/s], at the half step (leap-frog)
    std::vector<Vec3> spin;              ///< angular velocity [rad/s], at the half step
    std::vector<Vec3> force;             ///< total contact force of the last step [N]
    std::vector<Vec3> moment;            ///< total contact moment of the last step [N·m]
    std::vector<Vec3> applied_force;     ///< external force [N], added every step
    std::vector<Vec3> applied_moment;    ///< external moment [N·m], added every step
    std::vector<Vec3> start_position;    ///< position when added [m] (for displacement output)
    std::vector<double> radius;          ///< [m]
    std::vector<double> mass;            ///< [kg]
    std::vector<double> inertia;         ///< moment of inertia [kg·m²]
    std::vector<double> density;         ///< [kg/m³]
    std::vector<std::uint8_t> fixed;     ///< FixedDof flags
    std::vector<std::uint32_t> rotated;  ///< indices of the balls under a rigid rotation
    std::vector<RigidRotation> rotations;  ///< rigid rotations, parallel to rotated

private:
    std::unordered_map<std::uint64_t, std::size_t> index_;
    std::vector<std::uint32_t> by_id_;
    std::vector<std::int32_t> rotation_slot_;
};

}  // namespace crushlab
