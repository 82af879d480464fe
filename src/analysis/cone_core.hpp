#pragma once
/// \file The cone core under the loading plate (docs/lab-tests.md, "The cone core"): found kinematically
/// in the state just after failure — grown from the balls touching the plate through fully bonded joints,
/// but only into balls that move with the plate — and measured: diameter at the contact plane, depth,
/// apex angle fitted to its rim, ball count, shear share of the cracks on its boundary, and its velocity
/// relative to the rest of the specimen.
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

}  // namespace crushlab
