#include "analysis/cone_core.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace crushlab {

ConeCore find_cone_core(const ConeCoreInput& in) {
    ConeCore c;
    const std::size_t n = in.position_m.size();
    c.member.assign(n, 0);
    const Vec3 axis = normalized(in.plate_normal);
    const double speed = norm(in.plate_velocity_m_per_s);
    if (n == 0 || !(speed > 0)) {
        c.note = n == 0 ? "no balls" : "the plate does not move";
        return c;
    }
    const double limit = in.velocity_fraction * speed;
    const auto moves_with_plate = [&](std::size_t i) { return norm(in.velocity_m_per_s[i] - in.plate_velocity_m_per_s) < limit; };
    const auto height = [&](std::size_t i) { return dot(in.position_m[i] - in.plate_point_m, axis); };  // from the plate

    std::vector<std::vector<std::uint32_t>> next(n);
    for (const auto& [a, b] : in.intact_joints) {
        next[a].push_back(b);
        next[b].push_back(a);
    }
    std::vector<std::uint32_t> queue;
    std::size_t touching = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (height(i) <= 1.05 * in.radius_m[i]) {
            ++touching;
            if (moves_with_plate(i)) {
                c.member[i] = 1;
                queue.push_back(static_cast<std::uint32_t>(i));
            }
        }
    if (queue.empty()) {
        c.note = touching == 0 ? "no ball touches the plate" : "no ball under the plate moves with it";
        return c;
    }
    for (std::size_t q = 0; q < queue.size(); ++q)
        for (std::uint32_t j : next[queue[q]])
            if (!c.member[j] && moves_with_plate(j)) {
                c.member[j] = 1;
                queue.push_back(j);
            }
    c.found = true;
    c.balls = queue.size();

    // The axis through the core: the centroid of its balls, projected on the plate.
    Vec3 centre;
    double mean_r = 0;
    for (std::uint32_t i : queue) centre += in.position_m[i], mean_r += in.radius_m[i];
    centre = centre * (1.0 / static_cast<double>(queue.size()));
    mean_r /= static_cast<double>(queue.size());
    const auto lateral = [&](std::size_t i) {
        const Vec3 d = in.position_m[i] - centre;
        return norm(d - axis * dot(d, axis));
    };
    // Depth and the rim: per layer of one mean diameter, the largest distance from the axis.
    std::map<long, double> rim;
    for (std::uint32_t i : queue) {
        const double h = height(i);
        c.depth_m = std::max(c.depth_m, h + in.radius_m[i]);
        const long layer = static_cast<long>(std::floor(std::max(0.0, h) / (2 * mean_r)));
        double& r = rim[layer];
        r = std::max(r, lateral(i) + in.radius_m[i]);
    }
    c.diameter_m = 2 * rim.begin()->second;
    if (rim.size() >= 2) {
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (const auto& [layer, r] : rim) {
            const double h = (static_cast<double>(layer) + 0.5) * 2 * mean_r;
            sx += h, sy += r, sxx += h * h, sxy += h * r;
        }
        const double m = static_cast<double>(rim.size());
        const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
        c.apex_angle_deg = 2 * std::atan(std::abs(slope)) * 180.0 / std::numbers::pi;
        if (slope > 0) c.note = "the region widens with depth: not a cone (check the velocity picture)";
    } else {
        c.note = "the region is one layer deep: no apex angle";
    }
    std::size_t shear = 0;
    for (const auto& k : in.cracks)
        if (c.member[k.ball1] != c.member[k.ball2]) ++c.boundary_cracks, shear += k.shear;
    c.boundary_shear_share = c.boundary_cracks ? static_cast<double>(shear) / static_cast<double>(c.boundary_cracks) : 0.0;
    Vec3 v_in, v_out;
    std::size_t out = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (c.member[i]) v_in += in.velocity_m_per_s[i];
        else v_out += in.velocity_m_per_s[i], ++out;
    }
    v_in = v_in * (1.0 / static_cast<double>(c.balls));
    if (out) v_out = v_out * (1.0 / static_cast<double>(out));
    c.relative_velocity_m_per_s = norm(v_in - v_out);
    return c;
}

}  // namespace crushlab
