#include "model/wall.hpp"

#include <algorithm>
#include <numbers>

namespace crushlab {

std::vector<Wall> box_walls(const Vec3& lo, const Vec3& hi) {
    std::vector<Wall> walls(6);
    for (int a = 0; a < 3; ++a) {
        Vec3 axis;
        axis[a] = 1.0;
        Wall& low = walls[2 * static_cast<std::size_t>(a)];
        Wall& high = walls[2 * static_cast<std::size_t>(a) + 1];
        low.name = std::string(1, "xyz"[a]) + "_min";
        low.point_m = lo;
        low.normal = axis;
        high.name = std::string(1, "xyz"[a]) + "_max";
        high.point_m = hi;
        high.normal = -axis;
    }
    return walls;
}

double wall_area_m2(const Wall& w, double length_m) {
    switch (w.shape) {
        case WallShape::Rectangle: return 4.0 * w.half_extent_u_m * w.half_extent_v_m;
        case WallShape::Disk: return std::numbers::pi * w.radius_m * w.radius_m;
        case WallShape::Cylinder: return 2.0 * std::numbers::pi * w.radius_m * length_m;
        case WallShape::Sphere: return 4.0 * std::numbers::pi * w.radius_m * w.radius_m;
        case WallShape::Plane: return 0.0;
    }
    return 0.0;
}

bool closest_point_on_wall(const Wall& w, const Vec3& x, Vec3& closest) {
    const Vec3 d = x - w.point_m;
    const double s = dot(d, w.normal);
    if (w.shape == WallShape::Plane) {
        closest = x - w.normal * s;
        return true;  // an infinite plane holds the ball on either side: it cannot pass through
    }
    if (s < 0.0) return false;
    const Vec3 in_plane = d - w.normal * s;
    if (w.shape == WallShape::Rectangle) {
        const Vec3 axis_v = cross(w.normal, w.axis_u);
        const double u = std::clamp(dot(in_plane, w.axis_u), -w.half_extent_u_m, w.half_extent_u_m);
        const double v = std::clamp(dot(in_plane, axis_v), -w.half_extent_v_m, w.half_extent_v_m);
        closest = w.point_m + w.axis_u * u + axis_v * v;
        return true;
    }
    const double r = norm(in_plane);
    closest = r <= w.radius_m ? w.point_m + in_plane : w.point_m + in_plane * (w.radius_m / r);
    return true;
}

}  // namespace crushlab
