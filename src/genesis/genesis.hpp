#pragma once
/// \file Specimen genesis (docs/genesis.md): vessel → cloud → packing → radius scaling to the material
/// pressure → bonding (flat joints or parallel bonds) → release, with the genesis report.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "contact/bonded_model.hpp"
#include "core/vec3.hpp"
#include "model/ball_store.hpp"

namespace crushlab {

/// The vessel, which is also the specimen's final shape. Centred on the origin; axis along z.
struct VesselSpec {
    enum class Shape { Box, Cylinder, Sphere };
    Shape shape = Shape::Cylinder;
    Vec3 box_size_m;          ///< box edges [m]
    double diameter_m = 0.0;  ///< cylinder or sphere diameter [m]
    double height_m = 0.0;    ///< cylinder height [m]
    /// > 0: the round vessel made of flat facets, as PFC's material package makes its vessels (docs/genesis.md):
    /// the cylinder's side a prism of `facets` sides, the sphere a polyhedron of `facets` segments round z and
    /// facets/2 bands, with a vertex at each pole; every vertex on the round shape. 0: the exact round shape.
    int facets = 0;
    static constexpr int kMaxFacets = 720;  ///< the most facets a case or a specimen file may give
    double facet_rotation_deg = 0.0;  ///< azimuth about z of the first vertex [deg]
    /// true: the shape is carved from a box packing, keeping the balls whose centres lie inside it (PFC's range
    /// test by centroid), instead of packed in a vessel of its own shape (docs/genesis.md, `packing = "block"`).
    bool carved = false;

    /// A facet's plane: a point on it and the unit normal pointing into the vessel.
    struct Plane {
        Vec3 point_m, normal;
    };
    /// The facets' planes (empty for a round or box vessel); the cylinder's ends are not among them.
    std::vector<Plane> facet_planes() const;
    double volume_m3() const;
    double surface_area_m2() const;
    /// The smallest specimen dimension (the L of L/d) [m].
    double smallest_dimension_m() const;
};

/// What genesis needs.
struct GenesisSpec {
    VesselSpec vessel;
    double ball_diameter_min_m = 1.0e-3;
    double ball_diameter_max_m = 1.6e-3;
    double bulk_density_kg_per_m3 = 2650.0;  ///< density of the specimen, porosity included
    /// > 0: the balls' own density [kg/m³] instead (PFC's grain density, cm_densityCode 0); the balls are
    /// packed at this density, as they are at the bulk density otherwise, so one value gives one packing.
    double grain_density_kg_per_m3 = 0.0;
    /// The density the balls are packed at: the grain density if set, else the bulk density's value.
    double packing_density_kg_per_m3() const { return grain_density_kg_per_m3 > 0.0 ? grain_density_kg_per_m3 : bulk_density_kg_per_m3; }
    double cloud_porosity = 0.35;            ///< porosity of the initial (overlapping) cloud
    double material_pressure_pa = 1e5;       ///< P_m of the radius scaling
    double pressure_tolerance = 0.01;        ///< relative
    double equilibrium_ratio = 1e-2;         ///< mean unbalanced force / mean contact force at equilibrium
    BondedModel model = BondedModel::FlatJoint;  ///< which model bonds the specimen
    FlatJointParams flat_joint;              ///< model FlatJoint: the material (its E*, κ* also drive packing)
    ParallelBondSetup parallel_bond;         ///< model ParallelBond: the bonds, with the linear part's E*, κ*, μ
                                             ///< in its law (they drive packing, frictionless)
    std::uint64_t seed = 1;
    /// Imported balls (x, y, z, r) instead of a packed cloud; bonded and released the same way.
    std::vector<std::array<double, 4>> imported;
    BondedMaterial material() const { return {model, flat_joint, parallel_bond}; }
};

/// The genesis report (printed, stored in the specimen file and in genesis.json).
struct GenesisReport {
    std::size_t balls = 0;
    double porosity = 0;               ///< 1 − ΣV_balls / V_vessel
    double l_over_d = 0;               ///< smallest specimen dimension / median ball diameter
    double median_diameter_m = 0;
    double coordination = 0;           ///< 2 × (joints + touching linear pairs) / balls
    double bond_coordination = 0;      ///< 2 × joints / balls
    double bonded_elements_per_ball = 0;
    std::size_t joints = 0, joints_bonded = 0, joints_gapped = 0, joints_slit = 0;
    double packing_pressure_pa = 0;    ///< mean wall pressure after radius scaling
    double residual_pressure_pa = 0;   ///< mean wall pressure after bonding and equilibrium in the vessel
    double radius_scale = 1;           ///< the common radius factor of the scaling
    std::vector<double> shell_porosity;  ///< interior radial shells, inner to outer
    std::vector<double> layer_porosity;  ///< interior axial layers, bottom to top
    double interior_porosity = 0;
    double fabric_anisotropy = 0;      ///< largest eigenvalue of ⟨n⊗n⟩ over interior contacts − 1/3
    std::size_t floaters = 0;          ///< balls with fewer than 3 contacts
    std::size_t escaped = 0;           ///< balls found outside the vessel (+ one diameter) after release
    double ball_density_kg_per_m3 = 0;
    double kinetic_energy_j = 0;       ///< after release
    double unbalanced_ratio = 0;       ///< after release
    std::uint64_t steps = 0;
    std::uint64_t seed = 0;
    double wall_time_s = 0;
};

/// A bonded specimen: the balls at rest, the bonds (flat joints or parallel bonds) with their full state,
/// the material, the report.
struct Specimen {
    std::vector<BallSpec> balls;   ///< ids, positions, radii, ball densities
    BondedModel model = BondedModel::FlatJoint;
    JointTable joints;             ///< model FlatJoint: ball indices refer to balls' order
    FlatJointParams material;      ///< model FlatJoint: the material
    ParallelBondTable bonds;       ///< model ParallelBond: the bonds, ball indices as joints'
    ParallelBondSetup parallel_bond;  ///< model ParallelBond: the material, its linear part in the law
    VesselSpec vessel;
    GenesisReport report;
};

class Simulation;
/// Puts the specimen's bonds into sim, whose balls are the specimen's in order and whose linear contact is
/// specimen_linear(s): the seam through which a lab test takes any installed model.
void adopt_specimen_bonds(Simulation& sim, const Specimen& s);
/// The linear contact of the specimen's unbonded pairs (the material's E*, κ*, μ).
LinearParams specimen_linear(const Specimen& s);
/// The bonds in the specimen (joints or parallel bonds).
std::size_t specimen_bond_count(const Specimen& s);

/// Progress: stage name and a line of detail.
using GenesisProgress = std::function<void(const std::string& stage, const std::string& detail)>;

/// The box a carved specimen is packed in (docs/genesis.md): the shape's bounding box widened on every side by
/// kCarvingMarginDiameters of the largest balls, so that the carved surface lies beyond the box walls' layering.
/// For a shape packed in its own vessel, that vessel.
constexpr double kCarvingMarginDiameters = 4.0;
VesselSpec packing_vessel(const GenesisSpec& spec);

/// Builds the specimen. Deterministic for a given spec (and seed), for any thread count.
Specimen run_genesis(const GenesisSpec& spec, const GenesisProgress& progress = {});

class BinaryWriter;
class BinaryReader;

/// How a genesis stops and picks up again (docs/genesis.md, "Interrupted genesis"). The packing (steps 2–4,
/// nearly all of a genesis's time) passes a boundary every 100 steps; there it asks `stop` and, when that
/// says so or a checkpoint is due, hands its state to `save`. A genesis resumed from a saved state builds
/// the same specimen, bit for bit, as one that never stopped. Bonding and release (seconds) have no
/// boundary: a stop asked for then is not seen.
struct GenesisControl {
    std::function<bool(std::uint64_t step)> stop;  ///< true: save the state at this boundary and stop
    std::function<void(const BinaryWriter& state, std::uint64_t step)> save;  ///< keeps a saved state
    double checkpoint_every_s = 0.0;  ///< > 0: also save this often [s of wall time], at the next boundary
    BinaryReader* resume = nullptr;   ///< a state `save` was given, of this same spec, to continue from
};

/// run_genesis under control: the specimen, or none when control.stop stopped it (its state saved first).
/// A state that does not fit the spec is refused with InputError (the reader's file and the reason).
std::optional<Specimen> run_genesis(const GenesisSpec& spec, const GenesisProgress& progress, const GenesisControl& control);

}  // namespace crushlab
