#pragma once
/// \file The cone core under the loading plate (docs/lab-tests.md, "The cone core"), found in the state just
/// after failure by two rules, each grown from the balls touching the plate through fully bonded joints:
/// the kinematic rule grows only into balls that move with the plate; the bonded rule (the paper's
/// description, "a circular area under the loading plane with a significantly smaller number of cracks")
/// only into balls that keep a set share of their initial joints whole, and reports nothing when the region
/// leaks into a half. Both are measured alike: diameter at the contact plane, depth, apex angle fitted to
/// its rim, ball count, shear share of the cracks on its boundary, and its velocity relative to the rest.
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace crushlab {

/// The state the detection reads, by ball index (what a snapshot file holds as well).
struct ConeCoreInput {
    std::vector<Vec3> position_m, velocity_m_per_s;
    std::vector<double> radius_m;
    /// Joints still whole: every element bonded (ball indices).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> intact_joints;
    /// Broken elements so far (ball indices, shear or not), for the boundary's crack modes.
    struct Crack {
        std::uint32_t ball1, ball2;
        bool shear;
    };
    std::vector<Crack> cracks;
    Vec3 plate_point_m;              ///< a point of the loading plate
    Vec3 plate_normal;               ///< unit, from the plate into the specimen
    Vec3 plate_velocity_m_per_s;
    double velocity_fraction = 0.25; ///< grow into balls with |v − v_plate| < this × |v_plate|
};

struct ConeCore {
    bool found = false;
    std::string note;                ///< why not found, or what limits the measure
    std::size_t balls = 0;
    double diameter_m = 0;           ///< across the contact plane: twice the largest distance from the axis, radius included
    double depth_m = 0;              ///< from the contact plane along the normal, radius included
    double apex_angle_deg = 0;       ///< 2 atan of the rim's slope (radius against depth), least squares over layers
    double boundary_shear_share = 0; ///< shear share of the broken elements between the core and the rest
    std::size_t boundary_cracks = 0;
    double relative_velocity_m_per_s = 0;  ///< |mean velocity of the core − mean velocity of the rest|
    std::vector<std::uint8_t> member;      ///< per ball: 1 in the core
};

ConeCore find_cone_core(const ConeCoreInput& in);

/// The state the bonded rule reads, by ball index: every joint the run installed, whole or not.
struct BondedConeInput {
    std::vector<Vec3> position_m, velocity_m_per_s;
    std::vector<double> radius_m, mass_kg;
    struct Joint {
        std::uint32_t ball1, ball2;
        bool intact;  ///< active and every element bonded
    };
    std::vector<Joint> joints;
    std::vector<ConeCoreInput::Crack> cracks;
    Vec3 plate_point_m;
    Vec3 plate_normal;               ///< unit, from the plate into the specimen
    double joint_fraction = 0.5;     ///< a ball joins while it keeps at least this share of its joints whole
    double max_mass_share = 0.2;     ///< a region holding more of the specimen's mass has leaked: not found
};

/// The bonded rule. Found only if some ball touching the plate keeps its share, the region is at least
/// two mean ball diameters deep, and it holds at most max_mass_share of the mass; `note` says which
/// condition failed (the measured region is still reported then).
ConeCore find_bonded_cone(const BondedConeInput& in);

}  // namespace crushlab
