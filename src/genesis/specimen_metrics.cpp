#include "genesis/specimen_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace crushlab {

double largest_eigenvalue(double a00, double a11, double a22, double a01, double a02, double a12) {
    // Trigonometric solution of the characteristic cubic (symmetric matrix: real roots).
    const double p1 = a01 * a01 + a02 * a02 + a12 * a12;
    const double q = (a00 + a11 + a22) / 3.0;
    if (p1 == 0.0) return std::max({a00, a11, a22});
    const double p2 = (a00 - q) * (a00 - q) + (a11 - q) * (a11 - q) + (a22 - q) * (a22 - q) + 2.0 * p1;
    const double p = std::sqrt(p2 / 6.0);
    const double b00 = (a00 - q) / p, b11 = (a11 - q) / p, b22 = (a22 - q) / p;
    const double b01 = a01 / p, b02 = a02 / p, b12 = a12 / p;
    const double det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
    const double phi = std::acos(std::clamp(det / 2.0, -1.0, 1.0)) / 3.0;
    return q + 2.0 * p * std::cos(phi);
}

namespace {

double ball_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

/// Volume of a ball of radius r whose centre lies at distance d from the centre of a sphere of radius R,
/// that lies inside that sphere (the lens of two spheres, closed form).
double ball_inside_sphere(double R, double r, double d) {
    if (d + r <= R) return ball_volume(r);
    if (d >= R + r) return 0.0;
    if (d + R <= r) return ball_volume(R);
    return std::numbers::pi * (R + r - d) * (R + r - d) * (d * d + 2.0 * d * r - 3.0 * r * r + 2.0 * d * R + 6.0 * r * R - 3.0 * R * R) /
           (12.0 * d);
}

/// Radial coordinate of a point for shells (cylinder: from the axis; sphere and box: from the centre).
double radial(const VesselSpec& v, const Vec3& x) {
    return v.shape == VesselSpec::Shape::Cylinder ? std::hypot(x.x, x.y) : norm(x);
}

/// Porosity of bins of ball-centre volume: 1 − Σ(ball volumes whose centre falls in the bin) / bin volume.
std::vector<double> bin_porosity(const std::vector<double>& solid, const std::vector<double>& volume) {
    std::vector<double> out(solid.size());
    for (std::size_t k = 0; k < solid.size(); ++k) out[k] = volume[k] > 0.0 ? 1.0 - solid[k] / volume[k] : 0.0;
    return out;
}

}  // namespace

void describe_specimen(const Simulation& sim, const VesselSpec& v, GenesisReport& r) {
    const BallStore& b = sim.balls();
    const std::size_t n = b.size();
    r.balls = n;
    double solid = 0.0;
    std::vector<double> diameters(n);
    for (std::size_t i = 0; i < n; ++i) {
        solid += ball_volume(b.radius[i]);
        diameters[i] = 2.0 * b.radius[i];
    }
    r.porosity = 1.0 - solid / v.volume_m3();
    std::nth_element(diameters.begin(), diameters.begin() + static_cast<std::ptrdiff_t>(n / 2), diameters.end());
    r.median_diameter_m = n ? diameters[n / 2] : 0.0;
    r.l_over_d = r.median_diameter_m > 0 ? v.smallest_dimension_m() / r.median_diameter_m : 0.0;

    // Contacts: active joints (or intact parallel bonds) plus touching linear pairs (a parallel bond's pair
    // stays in the linear table: counted once).
    std::vector<std::uint32_t> contacts_of(n, 0);
    std::vector<Vec3> normals;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    const BondedPairs jt = sim.bonded_pairs();
    std::size_t active_joints = 0, bonded_elements = 0;
    for (std::size_t k = 0; k < jt.size(); ++k) {
        if (!jt.active[k]) continue;
        ++active_joints;
        bonded_elements += jt.bonded_elements[k];
        pairs.emplace_back(jt.ball1[k], jt.ball2[k]);
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> bonded_set;
    if (sim.bonded_model() == BondedModel::ParallelBond) {
        bonded_set = pairs;
        std::sort(bonded_set.begin(), bonded_set.end());
    }
    const BallContacts& c = sim.ball_contacts();
    for (std::size_t k = 0; k < c.size(); ++k)
        if (c.touching[k] && !std::binary_search(bonded_set.begin(), bonded_set.end(), std::pair{c.ball1[k], c.ball2[k]}))
            pairs.emplace_back(c.ball1[k], c.ball2[k]);
    for (const auto& [i, j] : pairs) {
        ++contacts_of[i];
        ++contacts_of[j];
    }
    r.coordination = n ? 2.0 * static_cast<double>(pairs.size()) / static_cast<double>(n) : 0.0;
    r.bond_coordination = n ? 2.0 * static_cast<double>(active_joints) / static_cast<double>(n) : 0.0;
    r.bonded_elements_per_ball = n ? static_cast<double>(bonded_elements) / static_cast<double>(n) : 0.0;
    const JointCounts& counts = sim.joint_counts();
    r.joints = counts.installed;
    r.joints_bonded = counts.bonded;
    r.joints_gapped = counts.gapped;
    r.joints_slit = counts.slit;
    r.floaters = static_cast<std::size_t>(std::count_if(contacts_of.begin(), contacts_of.end(), [](std::uint32_t k) { return k < 3; }));

    // Interior: a boundary layer of two median diameters excluded.
    const double layer = 2.0 * r.median_diameter_m;
    const Vec3 half = v.shape == VesselSpec::Shape::Box ? v.box_size_m * 0.5 : Vec3{0.5 * v.diameter_m, 0.5 * v.diameter_m, 0.5 * (v.shape == VesselSpec::Shape::Cylinder ? v.height_m : v.diameter_m)};
    // A faceted vessel's interior is the round one inside its facets (radius: the facets' distance from the axis
    // or the centre, the least of them).
    double round_radius = 0.5 * v.diameter_m;
    for (const VesselSpec::Plane& p : v.facet_planes()) round_radius = std::min(round_radius, -dot(p.point_m, p.normal));
    const double r_inner = (v.shape == VesselSpec::Shape::Box ? std::min(half.x, half.y) : round_radius) - layer;
    const double z_inner = v.shape == VesselSpec::Shape::Sphere ? r_inner : half.z - layer;
    auto interior = [&](const Vec3& x) {
        if (v.shape == VesselSpec::Shape::Box)
            return std::abs(x.x) <= half.x - layer && std::abs(x.y) <= half.y - layer && std::abs(x.z) <= z_inner;
        if (v.shape == VesselSpec::Shape::Cylinder) return std::hypot(x.x, x.y) <= r_inner && std::abs(x.z) <= z_inner;
        return norm(x) <= r_inner;
    };
    double interior_volume = 0.0;
    if (v.shape == VesselSpec::Shape::Box) interior_volume = 8.0 * (half.x - layer) * (half.y - layer) * z_inner;
    else if (v.shape == VesselSpec::Shape::Cylinder) interior_volume = std::numbers::pi * r_inner * r_inner * 2.0 * z_inner;
    else interior_volume = 4.0 / 3.0 * std::numbers::pi * std::pow(r_inner, 3);
    double interior_solid = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        if (v.shape == VesselSpec::Shape::Sphere)  // exact: each ball's lens with the interior sphere
            interior_solid += ball_inside_sphere(r_inner, b.radius[i], norm(b.position[i]));
        else if (interior(b.position[i]))
            interior_solid += ball_volume(b.radius[i]);
    r.interior_porosity = interior_volume > 0.0 ? 1.0 - interior_solid / interior_volume : 0.0;

    // Shells and axial layers of equal thickness, at least two median diameters thick (ball centres are
    // counted, so thinner bins would mostly measure where the centres happen to fall), at most 8.
    const int bins = static_cast<int>(std::clamp(std::floor(std::min(r_inner, z_inner) / layer), 1.0, 8.0));
    std::vector<double> shell_solid(static_cast<std::size_t>(bins), 0.0), shell_volume(static_cast<std::size_t>(bins), 0.0);
    std::vector<double> layer_solid(shell_solid), layer_volume(shell_volume);
    const double exponent = v.shape == VesselSpec::Shape::Cylinder ? 2.0 : 3.0;
    for (int k = 0; k < bins; ++k) {
        const double f0 = std::pow(static_cast<double>(k) / bins, exponent), f1 = std::pow(static_cast<double>(k + 1) / bins, exponent);
        shell_volume[static_cast<std::size_t>(k)] = interior_volume * (f1 - f0);
        const double z0 = -z_inner + 2.0 * z_inner * k / bins, z1 = -z_inner + 2.0 * z_inner * (k + 1) / bins;
        if (v.shape == VesselSpec::Shape::Sphere)
            layer_volume[static_cast<std::size_t>(k)] = std::numbers::pi * (r_inner * r_inner * (z1 - z0) - (z1 * z1 * z1 - z0 * z0 * z0) / 3.0);
        else
            layer_volume[static_cast<std::size_t>(k)] = interior_volume / bins;
    }
    if (v.shape == VesselSpec::Shape::Box) shell_volume.assign(static_cast<std::size_t>(bins), 0.0);  // shells need a round vessel
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& x = b.position[i];
        if (!interior(x)) continue;
        const double vol = ball_volume(b.radius[i]);
        if (v.shape == VesselSpec::Shape::Cylinder) {
            const double f = std::min(radial(v, x) / r_inner, 1.0);
            shell_solid[std::min<std::size_t>(static_cast<std::size_t>(f * bins), static_cast<std::size_t>(bins - 1))] += vol;
        }
        const double fz = (x.z + z_inner) / (2.0 * z_inner);
        layer_solid[std::min<std::size_t>(static_cast<std::size_t>(std::max(fz, 0.0) * bins), static_cast<std::size_t>(bins - 1))] += vol;
    }
    if (v.shape == VesselSpec::Shape::Sphere) {
        // Spherical shells exactly: each ball's volume inside every shell boundary (no centre counting).
        for (std::size_t i = 0; i < n; ++i) {
            const double d = norm(b.position[i]);
            double inside_before = 0.0;
            for (int k = 0; k < bins; ++k) {
                const double inside = ball_inside_sphere(r_inner * (k + 1) / bins, b.radius[i], d);
                shell_solid[static_cast<std::size_t>(k)] += inside - inside_before;
                inside_before = inside;
            }
        }
    }
    r.shell_porosity = v.shape == VesselSpec::Shape::Box ? std::vector<double>{} : bin_porosity(shell_solid, shell_volume);
    r.layer_porosity = bin_porosity(layer_solid, layer_volume);

    // Contact-normal fabric over interior contacts: largest eigenvalue of ⟨n⊗n⟩ − 1/3.
    double t[6] = {0, 0, 0, 0, 0, 0};
    std::size_t fabric_count = 0;
    for (const auto& [i, j] : pairs) {
        if (!interior(b.position[i]) || !interior(b.position[j])) continue;
        const Vec3 d = normalized(b.position[j] - b.position[i]);
        t[0] += d.x * d.x; t[1] += d.y * d.y; t[2] += d.z * d.z;
        t[3] += d.x * d.y; t[4] += d.x * d.z; t[5] += d.y * d.z;
        ++fabric_count;
    }
    if (fabric_count) {
        for (double& e : t) e /= static_cast<double>(fabric_count);
        r.fabric_anisotropy = largest_eigenvalue(t[0], t[1], t[2], t[3], t[4], t[5]) - 1.0 / 3.0;
    }

    // Shape kept: balls beyond the vessel grown by one largest diameter.
    double d_max = 0.0;
    for (std::size_t i = 0; i < n; ++i) d_max = std::max(d_max, 2.0 * b.radius[i]);
    r.escaped = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& x = b.position[i];
        bool out = false;
        if (v.shape == VesselSpec::Shape::Box)
            out = std::abs(x.x) > half.x + d_max || std::abs(x.y) > half.y + d_max || std::abs(x.z) > half.z + d_max;
        else if (v.shape == VesselSpec::Shape::Cylinder)
            out = std::hypot(x.x, x.y) > 0.5 * v.diameter_m + d_max || std::abs(x.z) > half.z + d_max;
        else
            out = norm(x) > 0.5 * v.diameter_m + d_max;
        r.escaped += out;
    }
}

}  // namespace crushlab
