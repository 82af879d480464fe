#include "model/ball_store.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <string>

namespace crushlab {
namespace {
double sphere_mass(double radius, double density) {
    return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}
}  // namespace

std::size_t BallStore::add(const BallSpec& s) {
    if (index_.count(s.id)) throw std::invalid_argument("duplicate ball id " + std::to_string(s.id));
    if (!(s.radius_m > 0.0)) throw std::invalid_argument("ball radius must be > 0");
    if (!(s.density_kg_per_m3 > 0.0)) throw std::invalid_argument("ball density must be > 0");
    const std::size_t i = size();
    id.push_back(s.id);
    position.push_back(s.position_m);
    velocity.push_back(s.velocity_m_per_s);
    spin.push_back(s.spin_rad_per_s);
    force.push_back({});
    moment.push_back({});
    applied_force.push_back(s.applied_force_n);
    applied_moment.push_back(s.applied_moment_n_m);
    start_position.push_back(s.position_m);
    radius.push_back(s.radius_m);
    density.push_back(s.density_kg_per_m3);
    const double m = sphere_mass(s.radius_m, s.density_kg_per_m3);
    mass.push_back(m);
    inertia.push_back(0.4 * m * s.radius_m * s.radius_m);
    fixed.push_back(s.fixed);
    rotation_slot_.push_back(-1);
    index_.emplace(s.id, i);
    // Keep by_id_ sorted: insertion at the right place (ids usually arrive in order).
    const auto pos = std::upper_bound(by_id_.begin(), by_id_.end(), s.id,
                                      [this](std::uint64_t v, std::uint32_t k) { return v < id[k]; });
    by_id_.insert(pos, static_cast<std::uint32_t>(i));
    if (s.rotation) {
        const RigidRotation& r = *s.rotation;
        set_rigid_rotation(i, r.axis, r.point_m, r.rate_rad_per_s, r.start_time_s);
    }
    return i;
}

std::optional<std::size_t> BallStore::index_of(std::uint64_t ball_id) const {
    const auto it = index_.find(ball_id);
    if (it == index_.end()) return std::nullopt;
    return it->second;
}

void BallStore::set_rigid_rotation(std::size_t i, const Vec3& axis, const Vec3& point_m,
                                   double rate_rad_per_s, double t0_s) {
    const RigidRotation r{normalized(axis), point_m, rate_rad_per_s, position[i], t0_s};
    if (rotation_slot_[i] >= 0) {
        rotations[static_cast<std::size_t>(rotation_slot_[i])] = r;
        return;
    }
    rotation_slot_[i] = static_cast<std::int32_t>(rotations.size());
    rotated.push_back(static_cast<std::uint32_t>(i));
    rotations.push_back(r);
}

void BallStore::set_radius(std::size_t i, double radius_m) {
    radius[i] = radius_m;
    mass[i] = sphere_mass(radius_m, density[i]);
    inertia[i] = 0.4 * mass[i] * radius_m * radius_m;
}

void BallStore::set_density(std::size_t i, double density_kg_per_m3) {
    density[i] = density_kg_per_m3;
    set_radius(i, radius[i]);
}

}  // namespace crushlab
