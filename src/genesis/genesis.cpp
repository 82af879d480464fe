#include "genesis/genesis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <tuple>

#include "core/binary_archive.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "engine/simulation.hpp"
#include "genesis/random_packing.hpp"
#include "genesis/specimen_metrics.hpp"
#include "search/neighbour_search.hpp"

namespace crushlab {

namespace {

/// The faceted sphere's faces (triangles at the poles, planar quads between), each wound the same way.
std::vector<std::vector<Vec3>> sphere_facets(const VesselSpec& v) {
    const int n = v.facets, bands = v.facets / 2;
    const double radius = 0.5 * v.diameter_m, rotation = v.facet_rotation_deg * std::numbers::pi / 180.0;
    const auto vertex = [&](int band, int j) {
        const double theta = std::numbers::pi * band / bands, phi = rotation + 2.0 * std::numbers::pi * j / n;
        if (band == 0) return Vec3{0, 0, radius};
        if (band == bands) return Vec3{0, 0, -radius};
        return Vec3{radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta)};
    };
    std::vector<std::vector<Vec3>> faces;
    for (int band = 0; band < bands; ++band)
        for (int j = 0; j < n; ++j) {
            if (band == 0) faces.push_back({vertex(0, 0), vertex(1, j), vertex(1, j + 1)});
            else if (band == bands - 1) faces.push_back({vertex(band, j), vertex(bands, 0), vertex(band, j + 1)});
            else faces.push_back({vertex(band, j), vertex(band + 1, j), vertex(band + 1, j + 1), vertex(band, j + 1)});
        }
    return faces;
}

/// The cylinder's polygonal cross-section: area and perimeter of the regular polygon inscribed in the circle.
double polygon_area(const VesselSpec& v) {
    const double r = 0.5 * v.diameter_m;
    return 0.5 * v.facets * r * r * std::sin(2.0 * std::numbers::pi / v.facets);
}
double polygon_perimeter(const VesselSpec& v) { return v.facets * v.diameter_m * std::sin(std::numbers::pi / v.facets); }

}  // namespace

std::vector<VesselSpec::Plane> VesselSpec::facet_planes() const {
    std::vector<Plane> planes;
    if (facets <= 0 || shape == Shape::Box) return planes;
    if (shape == Shape::Cylinder) {
        const double r = 0.5 * diameter_m, rotation = facet_rotation_deg * std::numbers::pi / 180.0;
        for (int j = 0; j < facets; ++j) {
            const double phi = rotation + 2.0 * std::numbers::pi * j / facets, mid = phi + std::numbers::pi / facets;
            planes.push_back({{r * std::cos(phi), r * std::sin(phi), 0.0}, {-std::cos(mid), -std::sin(mid), 0.0}});
        }
        return planes;
    }
    for (const std::vector<Vec3>& f : sphere_facets(*this)) {
        Vec3 n = normalized(cross(f[1] - f[0], f[2] - f[0]));
        if (dot(n, f[0]) > 0.0) n = n * -1.0;  // into the vessel, towards the centre
        planes.push_back({f[0], n});
    }
    return planes;
}

double VesselSpec::volume_m3() const {
    switch (shape) {
        case Shape::Box: return box_size_m.x * box_size_m.y * box_size_m.z;
        case Shape::Cylinder:
            return (facets > 0 ? polygon_area(*this) : std::numbers::pi / 4.0 * diameter_m * diameter_m) * height_m;
        case Shape::Sphere: {
            if (facets <= 0) return std::numbers::pi / 6.0 * diameter_m * diameter_m * diameter_m;
            double volume = 0.0;  // tetrahedra from the centre, each face fanned from its first vertex
            for (const std::vector<Vec3>& f : sphere_facets(*this))
                for (std::size_t k = 1; k + 1 < f.size(); ++k) volume += std::abs(dot(f[0], cross(f[k], f[k + 1]))) / 6.0;
            return volume;
        }
    }
    return 0.0;
}

double VesselSpec::surface_area_m2() const {
    const Vec3& s = box_size_m;
    switch (shape) {
        case Shape::Box: return 2.0 * (s.x * s.y + s.y * s.z + s.z * s.x);
        case Shape::Cylinder:
            if (facets > 0) return polygon_perimeter(*this) * height_m + 2.0 * polygon_area(*this);
            return std::numbers::pi * diameter_m * height_m + std::numbers::pi / 2.0 * diameter_m * diameter_m;
        case Shape::Sphere: {
            if (facets <= 0) return std::numbers::pi * diameter_m * diameter_m;
            double area = 0.0;
            for (const std::vector<Vec3>& f : sphere_facets(*this))
                for (std::size_t k = 1; k + 1 < f.size(); ++k) area += 0.5 * norm(cross(f[k] - f[0], f[k + 1] - f[0]));
            return area;
        }
    }
    return 0.0;
}

double VesselSpec::smallest_dimension_m() const {
    switch (shape) {
        case Shape::Box: return std::min({box_size_m.x, box_size_m.y, box_size_m.z});
        case Shape::Cylinder: return std::min(diameter_m, height_m);
        case Shape::Sphere: return diameter_m;
    }
    return 0.0;
}

namespace {

using Clock = std::chrono::steady_clock;

/// The vessel's frictionless walls.
std::vector<Wall> vessel_walls(const VesselSpec& v) {
    std::vector<Wall> walls;
    if (v.shape == VesselSpec::Shape::Box) {
        walls = box_walls(v.box_size_m * -0.5, v.box_size_m * 0.5);
    } else if (v.facets > 0) {  // flat facets in place of the round wall
        if (v.shape == VesselSpec::Shape::Cylinder) {
            walls = box_walls({0, 0, -0.5 * v.height_m}, {0, 0, 0.5 * v.height_m});
            walls.erase(walls.begin(), walls.begin() + 4);  // keep z_min, z_max
        }
        int k = 0;
        for (const VesselSpec::Plane& p : v.facet_planes()) {
            Wall facet;
            facet.name = "vessel_facet_" + std::to_string(k++);
            facet.point_m = p.point_m;
            facet.normal = p.normal;
            walls.push_back(facet);
        }
    } else if (v.shape == VesselSpec::Shape::Cylinder) {
        Wall side;
        side.name = "vessel_side";
        side.shape = WallShape::Cylinder;
        side.normal = {0, 0, 1};
        side.radius_m = 0.5 * v.diameter_m;
        walls = box_walls({0, 0, -0.5 * v.height_m}, {0, 0, 0.5 * v.height_m});
        walls.erase(walls.begin(), walls.begin() + 4);  // keep z_min, z_max
        walls.push_back(side);
    } else {
        Wall sphere;
        sphere.name = "vessel";
        sphere.shape = WallShape::Sphere;
        sphere.radius_m = 0.5 * v.diameter_m;
        walls.push_back(sphere);
    }
    for (Wall& w : walls) w.friction = 0.0;
    return walls;
}

/// Mean pressure of the balls on the vessel: Σ normal contact forces / vessel area.
double vessel_pressure(const Simulation& sim, const VesselSpec& v) {
    const WallContacts& wc = sim.wall_contacts();
    double total = 0.0;
    for (std::size_t k = 0; k < wc.size(); ++k)
        if (wc.touching[k]) total += dot(wc.force[k], wc.normal[k]);
    return total / v.surface_area_m2();
}

/// Mean unbalanced force over mean contact force (0 when nothing touches and nothing moves).
double unbalanced_ratio(const Simulation& sim) {
    const BallStore& b = sim.balls();
    double unbalanced = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) unbalanced += norm(b.force[i] + b.applied_force[i]);
    double contact = 0.0;
    std::size_t count = 0;
    const BallContacts& c = sim.ball_contacts();
    for (std::size_t k = 0; k < c.size(); ++k)
        if (c.touching[k]) { contact += norm(c.force[k]); ++count; }
    const JointTable& j = sim.joints();
    for (std::size_t k = 0; k < j.size(); ++k)
        if (j.active[k]) { contact += norm(j.force[k]); ++count; }
    if (count == 0 || contact == 0.0) return unbalanced == 0.0 ? 0.0 : 1.0;
    return (unbalanced / static_cast<double>(b.size())) / (contact / static_cast<double>(count));
}

/// Largest overlap of a ball pair relative to the smaller diameter.
double max_relative_overlap(const Simulation& sim) {
    const BallStore& b = sim.balls();
    const BallContacts& c = sim.ball_contacts();
    double worst = 0.0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const std::uint32_t i = c.ball1[k], j = c.ball2[k];
        const double overlap = b.radius[i] + b.radius[j] - norm(b.position[j] - b.position[i]);
        worst = std::max(worst, overlap / (2.0 * std::min(b.radius[i], b.radius[j])));
    }
    return worst;
}

void zero_velocities(Simulation& sim) {
    BallStore& b = sim.balls();
    std::fill(b.velocity.begin(), b.velocity.end(), Vec3{});
    std::fill(b.spin.begin(), b.spin.end(), Vec3{});
}

/// Steps in chunks until the unbalanced-force ratio is at most ratio, or max_steps. Returns steps taken.
std::uint64_t relax(Simulation& sim, double ratio, std::uint64_t max_steps) {
    std::uint64_t steps = 0;
    while (steps < max_steps) {
        sim.run(100);
        steps += 100;
        if (unbalanced_ratio(sim) <= ratio) break;
    }
    return steps;
}

/// Whether a ball lies wholly inside the vessel (planes: v.facet_planes()).
bool inside(const VesselSpec& v, const std::vector<VesselSpec::Plane>& planes, const Vec3& x, double r) {
    if (!planes.empty()) {
        for (const VesselSpec::Plane& p : planes)
            if (dot(x - p.point_m, p.normal) < r) return false;
        return v.shape == VesselSpec::Shape::Sphere || std::abs(x.z) <= 0.5 * v.height_m - r;
    }
    switch (v.shape) {
        case VesselSpec::Shape::Box:
            return std::abs(x.x) <= 0.5 * v.box_size_m.x - r && std::abs(x.y) <= 0.5 * v.box_size_m.y - r &&
                   std::abs(x.z) <= 0.5 * v.box_size_m.z - r;
        case VesselSpec::Shape::Cylinder:
            return std::hypot(x.x, x.y) <= 0.5 * v.diameter_m - r && std::abs(x.z) <= 0.5 * v.height_m - r;
        case VesselSpec::Shape::Sphere: return norm(x) <= 0.5 * v.diameter_m - r;
    }
    return false;
}

Vec3 bounding_half(const VesselSpec& v) {
    switch (v.shape) {
        case VesselSpec::Shape::Box: return v.box_size_m * 0.5;
        case VesselSpec::Shape::Cylinder: return {0.5 * v.diameter_m, 0.5 * v.diameter_m, 0.5 * v.height_m};
        case VesselSpec::Shape::Sphere: return {0.5 * v.diameter_m, 0.5 * v.diameter_m, 0.5 * v.diameter_m};
    }
    return {};
}

/// The seeded cloud: N balls at the cloud porosity, diameters uniform by number, overlaps allowed.
std::vector<BallSpec> cloud(const GenesisSpec& s, const VesselSpec& vessel) {
    const double a = s.ball_diameter_min_m, b = s.ball_diameter_max_m;
    const double mean_d3 = b > a ? (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a)) : a * a * a;
    const double mean_volume = std::numbers::pi / 6.0 * mean_d3;
    const auto n = static_cast<std::size_t>(std::llround((1.0 - s.cloud_porosity) * vessel.volume_m3() / mean_volume));
    Rng rng(s.seed);
    const Vec3 half = bounding_half(vessel);
    const std::vector<VesselSpec::Plane> planes = vessel.facet_planes();
    std::vector<BallSpec> balls(n);
    for (std::size_t k = 0; k < n; ++k) {
        BallSpec& ball = balls[k];
        ball.id = k + 1;
        ball.radius_m = 0.5 * rng.uniform(a, b);
        ball.density_kg_per_m3 = s.packing_density_kg_per_m3();
        do {
            ball.position_m = {rng.uniform(-half.x, half.x), rng.uniform(-half.y, half.y), rng.uniform(-half.z, half.z)};
        } while (!inside(vessel, planes, ball.position_m, ball.radius_m));
    }
    return balls;
}

/// Mean overlap and mean radius sum of the touching ball pairs.
std::pair<double, double> mean_overlap(const Simulation& sim) {
    const BallStore& b = sim.balls();
    const BallContacts& c = sim.ball_contacts();
    double overlap = 0.0, length = 0.0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const std::uint32_t i = c.ball1[k], j = c.ball2[k];
        const double o = b.radius[i] + b.radius[j] - norm(b.position[j] - b.position[i]);
        if (o > 0.0) { overlap += o; length += b.radius[i] + b.radius[j]; ++count; }
    }
    if (count == 0) return {0.0, 0.0};
    return {overlap / static_cast<double>(count), length / static_cast<double>(count)};
}

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
    char buf[256];
    std::snprintf(buf, sizeof buf, format, a, b, c);
    return buf;
}

// The packing's boundaries (docs/genesis.md, "Interrupted genesis"): where in steps 2–4 a genesis is, the
// top of a 100-step loop, and everything outside the simulation that the rest of the packing needs.
enum class PackPhase : std::uint8_t { Packing = 1, Relax = 2, Scale = 3, Settle = 4 };
constexpr std::uint32_t kPackStateVersion = 1;

struct PackPosition {
    PackPhase phase = PackPhase::Packing;
    std::uint32_t iteration = 0;  ///< the radius scaling's iteration (Scale, Settle)
    std::uint64_t steps = 0;      ///< steps of the current loop done
    double scale = 1.0;           ///< the radius factor so far
};

const char* phase_name(PackPhase p) {
    switch (p) {
        case PackPhase::Packing: return "packing";
        case PackPhase::Relax: return "relax";
        case PackPhase::Scale: return "scaling";
        case PackPhase::Settle: return "settle";
    }
    return "?";
}

struct GenesisStop {};  // unwinds a stopped packing to run_genesis (after its state is saved)

class Boundaries {
public:
    Boundaries(Simulation& sim, const GenesisControl& c, double earlier_s)
        : sim_(sim), control_(c), earlier_s_(earlier_s), start_(std::chrono::steady_clock::now()), last_save_(start_) {}

    /// At the top of a 100-step loop: saves the state when a checkpoint is due or a stop is asked for, and
    /// unwinds after a stop.
    void at(const PackPosition& p) {
        const bool stop = control_.stop && control_.stop(sim_.step_count());
        const auto now = std::chrono::steady_clock::now();
        const bool due = control_.checkpoint_every_s > 0.0 &&
                         std::chrono::duration<double>(now - last_save_).count() >= control_.checkpoint_every_s;
        if ((stop || due) && control_.save) {
            BinaryWriter w;
            w.put(kPackStateVersion);
            w.put(static_cast<std::uint8_t>(p.phase));
            w.put(p.iteration);
            w.put(p.steps);
            w.put(p.scale);
            w.put(earlier_s_ + std::chrono::duration<double>(now - start_).count());
            sim_.save_state(w);
            control_.save(w, sim_.step_count());
            last_save_ = std::chrono::steady_clock::now();
        }
        if (stop) throw GenesisStop{};
    }

private:
    Simulation& sim_;
    const GenesisControl& control_;
    double earlier_s_;
    std::chrono::steady_clock::time_point start_, last_save_;
};

/// The position a saved state holds, with the simulation (its cloud and vessel already in place) restored
/// to it; the wall time of genesis before it in earlier_s.
PackPosition restore_pack_state(BinaryReader& r, Simulation& sim, double& earlier_s) {
    if (r.get<std::uint32_t>() != kPackStateVersion) r.fail("it holds a genesis state of another format");
    PackPosition p;
    const auto phase = r.get<std::uint8_t>();
    if (phase < 1 || phase > 4) r.fail("its genesis stage is not one of the packing's");
    p.phase = static_cast<PackPhase>(phase);
    p.iteration = r.get<std::uint32_t>();
    p.steps = r.get<std::uint64_t>();
    p.scale = r.get<double>();
    earlier_s = r.get<double>();
    sim.load_state(r);
    if (!r.done()) r.fail("it has data after the genesis state");
    return p;
}

/// relax() with a boundary at the top of each 100 steps, at position `at` (at.steps: the steps it has done).
std::uint64_t relax_at(Simulation& sim, double ratio, std::uint64_t max_steps, Boundaries& b, PackPosition at) {
    std::uint64_t steps = at.steps;
    while (steps < max_steps) {
        at.steps = steps;
        b.at(at);
        sim.run(100);
        steps += 100;
        if (unbalanced_ratio(sim) <= ratio) break;
    }
    return steps;
}

/// Steps 2–4 of docs/genesis.md in vessel v: the cloud, its packing and the radius scaling to the material
/// pressure, with boundaries; from a saved state when control.resume holds one. Returns the packing
/// pressure and the radius factor.
std::pair<double, double> pack(Simulation& sim, const GenesisSpec& s, const VesselSpec& v, const GenesisProgress& say,
                               const GenesisControl& control, double& earlier_s) {
    std::vector<BallSpec> balls = cloud(s, v);
    sort_spatially(balls);  // memory order follows space: the packing steps run much faster
    for (const BallSpec& b : balls) sim.balls().add(b);
    for (const Wall& w : vessel_walls(v)) sim.add_wall(w);
    // A resumed packing: the same cloud and vessel, then the saved state over them.
    std::optional<PackPosition> from;
    if (control.resume) {
        from = restore_pack_state(*control.resume, sim, earlier_s);
        say("resume", std::string("from a checkpoint at step ") + std::to_string(sim.step_count()) + " (" +
                          phase_name(from->phase) + (from->phase >= PackPhase::Scale ? ", iteration " + std::to_string(from->iteration) : "") + ")");
    } else {
        say("cloud", std::to_string(sim.balls().size()) + " balls at porosity " + fmt("%.3f", s.cloud_porosity));
    }
    Boundaries b(sim, control, earlier_s);
    const PackPhase start = from ? from->phase : PackPhase::Packing;
    double scale = from ? from->scale : 1.0;

    // Packing: velocities zeroed every few steps until the largest overlap is a quarter diameter.
    if (start == PackPhase::Packing) {
        std::uint64_t steps = 1;
        if (from) {
            steps = from->steps;
        } else {
            sim.run(1);  // builds the neighbour list the overlap measure reads
            zero_velocities(sim);
        }
        double worst = max_relative_overlap(sim);
        while (worst > 0.25 && steps < 400000) {
            b.at({PackPhase::Packing, 0, steps, scale});
            for (int k = 0; k < 10; ++k) {
                sim.run(10);
                zero_velocities(sim);
            }
            steps += 100;
            worst = max_relative_overlap(sim);
        }
        say("packing", fmt("largest overlap %.3f d after %.0f steps", worst, static_cast<double>(steps)));
    }
    // A short relaxation only: the scaling below relaxes between its steps anyway.
    if (start <= PackPhase::Relax) {
        const std::uint64_t steps =
            relax_at(sim, 1e-2, 3000, b, {PackPhase::Relax, 0, start == PackPhase::Relax ? from->steps : 0, scale});
        say("relax", fmt("unbalanced ratio %.2e after %.0f steps, pressure %.4g Pa", unbalanced_ratio(sim),
                         static_cast<double>(steps), vessel_pressure(sim, v)));
    }

    // Radius scaling: one common factor, Newton steps on the mean overlap, until P = P_m within 1 %. An
    // iteration resumed in its relaxation has made its decision and scaled already: it relaxes on.
    double pressure = vessel_pressure(sim, v);
    const bool resumed_in_scaling = start >= PackPhase::Scale;
    for (std::uint32_t iteration = resumed_in_scaling ? from->iteration : 0; iteration < 200; ++iteration) {
        const bool resumed_here = resumed_in_scaling && iteration == from->iteration;
        bool settle = resumed_here && from->phase == PackPhase::Settle;
        if (!resumed_here) {
            // At the target: settle fully without scaling, then look again (settling lowers P a little).
            settle = std::abs(pressure / s.material_pressure_pa - 1.0) <= s.pressure_tolerance;
            if (settle && unbalanced_ratio(sim) <= s.equilibrium_ratio) break;
        }
        if (!settle && !resumed_here) {
            const auto [overlap, length] = mean_overlap(sim);
            double factor = 1.0005;
            if (pressure > 0.0 && overlap > 0.0) {
                const double target = overlap * s.material_pressure_pa / pressure;
                factor = 1.0 - (overlap - target) / length;
            }
            factor = std::clamp(factor, 0.97, 1.03);
            scale *= factor;
            BallStore& balls_now = sim.balls();
            for (std::size_t i = 0; i < balls_now.size(); ++i) balls_now.set_radius(i, balls_now.radius[i] * factor);
            sim.invalidate_neighbours();
        }
        const PackPosition at{settle ? PackPhase::Settle : PackPhase::Scale, iteration, resumed_here ? from->steps : 0, scale};
        relax_at(sim, settle ? s.equilibrium_ratio : 1e-2, settle ? 10000 : 5000, b, at);
        pressure = vessel_pressure(sim, v);
        if (settle)
            say("settle", fmt("pressure %.5g Pa, unbalanced ratio %.2e", pressure, unbalanced_ratio(sim)));
        else
            say("scaling", fmt("radius factor %.6f, pressure %.5g Pa (target %.5g Pa)", scale, pressure,
                               s.material_pressure_pa));
    }
    return {pressure, scale};
}

}  // namespace

VesselSpec packing_vessel(const GenesisSpec& s) {
    if (!s.vessel.carved) return s.vessel;
    VesselSpec box;
    box.shape = VesselSpec::Shape::Box;
    box.box_size_m = bounding_half(s.vessel) * 2.0 + Vec3{1.0, 1.0, 1.0} * (2.0 * kCarvingMarginDiameters * s.ball_diameter_max_m);
    return box;
}

namespace {

Specimen build_specimen(const GenesisSpec& s, const GenesisProgress& progress, const GenesisControl& control) {
    const auto start = Clock::now();
    auto say = [&](const std::string& stage, const std::string& detail) {
        if (progress) progress(stage, detail);
    };
    SimulationSettings settings;
    settings.linear = s.material().linear();
    settings.linear.friction = 0.0;  // packing is frictionless
    settings.damping = 0.7;
    settings.skin_m = 0.1 * s.ball_diameter_min_m;
    Simulation sim(settings);
    const bool imported = !s.imported.empty();
    // A listed ball (imported, or kept by the carve), numbered in the order given.
    auto add_listed = [&](const Vec3& position, double radius) {
        BallSpec b;
        b.id = sim.balls().size() + 1;
        b.position_m = position;
        b.radius_m = radius;
        b.density_kg_per_m3 = s.packing_density_kg_per_m3();
        sim.balls().add(b);
    };
    double out_packing_pressure = 0.0, out_scale = 1.0;
    double earlier_s = 0.0;  // genesis's wall time before a resumption
    if (imported) {
        if (control.resume) control.resume->fail("an imported packing has no genesis state to resume");
        for (const auto& row : s.imported) add_listed({row[0], row[1], row[2]}, row[3]);
        say("import", std::to_string(sim.balls().size()) + " balls");
    } else if (!s.vessel.carved) {
        std::tie(out_packing_pressure, out_scale) = pack(sim, s, s.vessel, say, control, earlier_s);
    } else {
        // Packed in a box round the shape, then carved: the balls whose centres lie inside it, in the box's
        // (spatial) order, numbered anew.
        Simulation box(settings);
        std::tie(out_packing_pressure, out_scale) = pack(box, s, packing_vessel(s), say, control, earlier_s);
        const BallStore& from = box.balls();
        const std::vector<VesselSpec::Plane> planes = s.vessel.facet_planes();
        for (std::size_t i = 0; i < from.size(); ++i)
            if (inside(s.vessel, planes, from.position[i], 0.0)) add_listed(from.position[i], from.radius[i]);
        say("carve", std::to_string(sim.balls().size()) + " of the box's " + std::to_string(from.size()) +
                         " balls have their centres inside the shape");
    }

    // Bonding: every pair with gap ≤ g_i gets a stress-free flat joint (the global layout: a run turns it)
    // or parallel bond; later contacts are frictional.
    sim.settings().linear.friction = s.material().linear().friction;
    zero_velocities(sim);
    const std::size_t joints = sim.install_bonds(s.material());
    say("bonding", std::to_string(joints) + (s.model == BondedModel::FlatJoint ? " flat joints" : " parallel bonds"));
    double residual = 0.0;
    if (!imported && !s.vessel.carved) {
        sim.make_wall_contacts_stress_free();  // the vessel's push vanishes with the packing's (our choice)
        relax(sim, s.equilibrium_ratio, 20000);
        residual = vessel_pressure(sim, s.vessel);
        sim.clear_walls();
    }
    zero_velocities(sim);
    relax(sim, s.equilibrium_ratio, 20000);
    say("release", fmt("residual pressure %.3g Pa, unbalanced ratio %.2e", residual, unbalanced_ratio(sim)));

    // Ball density from the bulk density, ρ_ball = ρ_bulk · V_specimen / ΣV_balls, or the grain density as given.
    BallStore& b = sim.balls();
    double ball_volume = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) ball_volume += 4.0 / 3.0 * std::numbers::pi * std::pow(b.radius[i], 3);
    const double ball_density = s.grain_density_kg_per_m3 > 0.0 ? s.grain_density_kg_per_m3
                                                                 : s.bulk_density_kg_per_m3 * s.vessel.volume_m3() / ball_volume;
    for (std::size_t i = 0; i < b.size(); ++i) b.set_density(i, ball_density);

    Specimen out;
    out.model = s.model;
    out.material = s.flat_joint;
    out.parallel_bond = sim.parallel_bond_setup();
    out.vessel = s.vessel;
    out.joints = sim.joints();
    out.bonds = sim.parallel_bonds();
    out.balls.resize(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
        BallSpec& ball = out.balls[i];
        ball.id = b.id[i];
        ball.position_m = b.position[i];
        ball.radius_m = b.radius[i];
        ball.density_kg_per_m3 = ball_density;
    }
    GenesisReport& r = out.report;
    describe_specimen(sim, s.vessel, r);
    r.packing_pressure_pa = out_packing_pressure;
    r.radius_scale = out_scale;
    r.residual_pressure_pa = residual;
    r.ball_density_kg_per_m3 = ball_density;
    r.kinetic_energy_j = sim.kinetic_energy_j();
    r.unbalanced_ratio = unbalanced_ratio(sim);
    r.steps = sim.step_count();
    r.seed = s.seed;
    r.wall_time_s = earlier_s + std::chrono::duration<double>(Clock::now() - start).count();
    return out;
}

}  // namespace

Specimen run_genesis(const GenesisSpec& s, const GenesisProgress& progress) {
    return *run_genesis(s, progress, GenesisControl{});
}

std::optional<Specimen> run_genesis(const GenesisSpec& s, const GenesisProgress& progress, const GenesisControl& control) {
    try {
        return build_specimen(s, progress, control);
    } catch (const GenesisStop&) {
        return std::nullopt;
    }
}

void adopt_specimen_bonds(Simulation& sim, const Specimen& s) {
    if (s.model == BondedModel::FlatJoint) sim.adopt_flat_joints(s.joints, s.material);
    else sim.adopt_parallel_bonds(s.bonds, s.parallel_bond);
}

LinearParams specimen_linear(const Specimen& s) { return BondedMaterial{s.model, s.material, s.parallel_bond}.linear(); }

std::size_t specimen_bond_count(const Specimen& s) {
    return s.model == BondedModel::FlatJoint ? s.joints.size() : s.bonds.size();
}

}  // namespace crushlab
