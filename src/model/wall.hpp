#pragma once
/// \file Walls: infinite planes and finite planar platens, moving at a prescribed velocity.
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace crushlab {

enum class WallShape { Plane, Rectangle, Disk, Cylinder, Sphere };

/// A rigid wall. Planes, rectangles and disks hold balls on the side their normal points to; a cylinder
/// (infinite, axis along normal through point_m) and a sphere (centre point_m) hold them inside.
struct Wall {
    std::string name;                 ///< unique name, used in history columns
    WallShape shape = WallShape::Plane;
    Vec3 point_m;                     ///< a point on the plane; the centre of a rectangle or disk [m]
    Vec3 normal;                      ///< unit normal, pointing towards the balls it holds
    Vec3 axis_u;                      ///< rectangle: unit in-plane axis of half_extent_u
    double half_extent_u_m = 0.0;     ///< rectangle half-size along axis_u [m]
    double half_extent_v_m = 0.0;     ///< rectangle half-size along normal × axis_u [m]
    double radius_m = 0.0;            ///< disk, cylinder or sphere radius [m]
    Vec3 velocity_m_per_s;            ///< prescribed translation velocity [m/s]
    bool stress_free_start = false;   ///< contacts present when the run starts begin at zero force
    double friction = -1.0;           ///< wall–ball friction coefficient; < 0: the linear model's μ
    double effective_modulus_pa = -1.0;  ///< E* of its contacts, k_n = π·r·E* (L = r); < 0: the linear model's E*

    // Measured every step (written by the engine):
    Vec3 force_n;                     ///< total force the balls exert on the wall [N]
    Vec3 start_point_m;               ///< point_m when the wall was added [m]

    /// Normal force on the wall, positive when the balls push it (compression) [N].
    double normal_force_n() const { return -dot(force_n, normal); }
};

/// Area of the wall a ball can press on, for pressures [m²]; infinite shapes give 0 (the caller knows
/// the part that matters). Cylinder: lateral area per metre of axis times length_m.
double wall_area_m2(const Wall& w, double length_m = 0.0);

/// The six infinite planes bounding the box [lo, hi], normals pointing inwards, named x_min, x_max,
/// y_min, y_max, z_min, z_max.
std::vector<Wall> box_walls(const Vec3& lo, const Vec3& hi);

/// Closest point of the wall's face to x; for x behind the face (on the side away from the normal)
/// returns false.
bool closest_point_on_wall(const Wall& w, const Vec3& x, Vec3& closest);

}  // namespace crushlab
