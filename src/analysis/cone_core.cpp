#include "analysis/cone_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

namespace crushlab {

namespace {

// Grows a region from the balls touching the plate (within 1.05 radii) that pass `admit`, through the
// whole-joint neighbours `next` into balls that pass it too; flags them in member and returns them in
// order. `touching` counts the balls under the plate.
template <class Admit>
std::vector<std::uint32_t> grow_from_plate(const std::vector<Vec3>& position, const std::vector<double>& radius,
                                           const Vec3& plate_point, const Vec3& axis,
                                           const std::vector<std::vector<std::uint32_t>>& next, Admit admit,
                                           std::vector<std::uint8_t>& member, std::size_t& touching) {
    std::vector<std::uint32_t> queue;
    touching = 0;
    for (std::size_t i = 0; i < position.size(); ++i)
        if (dot(position[i] - plate_point, axis) <= 1.05 * radius[i]) {
            ++touching;
            if (admit(i)) {
                member[i] = 1;
                queue.push_back(static_cast<std::uint32_t>(i));
            }
        }
    for (std::size_t q = 0; q < queue.size(); ++q)
        for (std::uint32_t j : next[queue[q]])
            if (!member[j] && admit(j)) {
                member[j] = 1;
                queue.push_back(j);
            }
    return queue;
}

// Measures the region `queue` (its members flagged in c.member): size, depth, rim and apex, boundary
// cracks and relative velocity.
void measure_region(ConeCore& c, const std::vector<std::uint32_t>& queue, const std::vector<Vec3>& position,
                    const std::vector<Vec3>& velocity, const std::vector<double>& radius,
                    const std::vector<ConeCoreInput::Crack>& cracks, const Vec3& plate_point, const Vec3& axis) {
    const std::size_t n = position.size();
    const auto height = [&](std::size_t i) { return dot(position[i] - plate_point, axis); };  // from the plate
    c.balls = queue.size();

    // The axis through the core: the centroid of its balls, projected on the plate.
    Vec3 centre;
    double mean_r = 0;
    for (std::uint32_t i : queue) centre += position[i], mean_r += radius[i];
    centre = centre * (1.0 / static_cast<double>(queue.size()));
    mean_r /= static_cast<double>(queue.size());
    const auto lateral = [&](std::size_t i) {
        const Vec3 d = position[i] - centre;
        return norm(d - axis * dot(d, axis));
    };
    // Depth and the rim: per layer of one mean diameter, the largest distance from the axis.
    std::map<long, double> rim;
    for (std::uint32_t i : queue) {
        const double h = height(i);
        c.depth_m = std::max(c.depth_m, h + radius[i]);
        const long layer = static_cast<long>(std::floor(std::max(0.0, h) / (2 * mean_r)));
        double& r = rim[layer];
        r = std::max(r, lateral(i) + radius[i]);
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
    for (const auto& k : cracks)
        if (c.member[k.ball1] != c.member[k.ball2]) ++c.boundary_cracks, shear += k.shear;
    c.boundary_shear_share = c.boundary_cracks ? static_cast<double>(shear) / static_cast<double>(c.boundary_cracks) : 0.0;
    Vec3 v_in, v_out;
    std::size_t out = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (c.member[i]) v_in += velocity[i];
        else v_out += velocity[i], ++out;
    }
    v_in = v_in * (1.0 / static_cast<double>(c.balls));
    if (out) v_out = v_out * (1.0 / static_cast<double>(out));
    c.relative_velocity_m_per_s = norm(v_in - v_out);
}

}  // namespace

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
    std::vector<std::vector<std::uint32_t>> next(n);
    for (const auto& [a, b] : in.intact_joints) {
        next[a].push_back(b);
        next[b].push_back(a);
    }
    std::size_t touching = 0;
    const std::vector<std::uint32_t> queue =
        grow_from_plate(in.position_m, in.radius_m, in.plate_point_m, axis, next, moves_with_plate, c.member, touching);
    if (queue.empty()) {
        c.note = touching == 0 ? "no ball touches the plate" : "no ball under the plate moves with it";
        return c;
    }
    c.found = true;
    measure_region(c, queue, in.position_m, in.velocity_m_per_s, in.radius_m, in.cracks, in.plate_point_m, axis);
    return c;
}

ConeCore find_bonded_cone(const BondedConeInput& in) {
    ConeCore c;
    const std::size_t n = in.position_m.size();
    c.member.assign(n, 0);
    if (n == 0) {
        c.note = "no balls";
        return c;
    }
    const Vec3 axis = normalized(in.plate_normal);
    std::vector<std::uint32_t> installed(n, 0), whole(n, 0);
    std::vector<std::vector<std::uint32_t>> next(n);
    for (const auto& j : in.joints) {
        ++installed[j.ball1], ++installed[j.ball2];
        if (!j.intact) continue;
        ++whole[j.ball1], ++whole[j.ball2];
        next[j.ball1].push_back(j.ball2);
        next[j.ball2].push_back(j.ball1);
    }
    const auto keeps = [&](std::size_t i) {
        return installed[i] > 0 && static_cast<double>(whole[i]) >= in.joint_fraction * static_cast<double>(installed[i]);
    };
    std::size_t touching = 0;
    const std::vector<std::uint32_t> queue =
        grow_from_plate(in.position_m, in.radius_m, in.plate_point_m, axis, next, keeps, c.member, touching);
    if (queue.empty()) {
        char b[200];
        std::snprintf(b, sizeof b, "none of the %zu balls under the plate keeps %.0f %% of its joints whole (crushed)", touching,
                      100 * in.joint_fraction);
        c.note = touching == 0 ? "no ball touches the plate" : b;
        return c;
    }
    measure_region(c, queue, in.position_m, in.velocity_m_per_s, in.radius_m, in.cracks, in.plate_point_m, axis);
    double mass = 0, region = 0, mean_d = 0;
    for (std::size_t i = 0; i < n; ++i) mass += in.mass_kg[i];
    for (std::uint32_t i : queue) region += in.mass_kg[i], mean_d += 2 * in.radius_m[i];
    mean_d /= static_cast<double>(queue.size());
    char b[200];
    if (region > in.max_mass_share * mass) {
        std::snprintf(b, sizeof b, "the region grew to %.0f %% of the mass (more than %.0f %%): it leaked into a half", 100 * region / mass,
                      100 * in.max_mass_share);
        c.note = b;
    } else if (c.depth_m < 2 * mean_d) {
        std::snprintf(b, sizeof b, "the region is %.2f mm deep, less than two ball diameters: the balls stuck to the plate, not a core",
                      1e3 * c.depth_m);
        c.note = b;
    } else {
        c.found = true;
    }
    return c;
}

}  // namespace crushlab
