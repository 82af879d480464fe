#include "io/genesis_case.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "io/case_file.hpp"
#include "io/material_tables.hpp"
#include "io/run_directory.hpp"
#include "io/toml_reader.hpp"

namespace crushlab {

namespace {

VesselSpec read_vessel(TableReader& r) {
    VesselSpec v;
    const std::string shape = r.string("vessel", {"box", "cylinder", "sphere"});
    if (shape == "box") {
        v.shape = VesselSpec::Shape::Box;
        v.box_size_m = r.vec3("size_m", Range::positive());
    } else if (shape == "cylinder") {
        v.shape = VesselSpec::Shape::Cylinder;
        v.diameter_m = r.number("diameter_m", Range::positive());
        v.height_m = r.number("height_m", Range::positive());
    } else {
        v.shape = VesselSpec::Shape::Sphere;
        v.diameter_m = r.number("diameter_m", Range::positive());
    }
    // Flat facets in place of the round wall (PFC's vessels are faceted; docs/genesis.md).
    if (r.has("vessel_facets")) {
        if (v.shape == VesselSpec::Shape::Box)
            r.fail("vessel_facets", r.node("vessel_facets"), "applies to a cylinder or a sphere vessel only (a box is flat already)");
        v.facets = static_cast<int>(r.integer("vessel_facets", 0, VesselSpec::kMaxFacets));
        const bool sphere = v.shape == VesselSpec::Shape::Sphere;
        if (v.facets != 0 && (v.facets < (sphere ? 4 : 3) || (sphere && v.facets % 2 != 0)))
            r.fail("vessel_facets", r.node("vessel_facets"),
                   sphere ? "must be 0 (a round sphere) or an even number of segments of at least 4"
                          : "must be 0 (a round cylinder) or a number of sides of at least 3");
    }
    if (r.has("vessel_facet_rotation_deg")) {
        if (v.facets == 0)
            r.fail("vessel_facet_rotation_deg", r.node("vessel_facet_rotation_deg"), "needs vessel_facets > 0");
        v.facet_rotation_deg = r.number("vessel_facet_rotation_deg", Range::closed(-360.0, 360.0));
    }
    return v;
}

}  // namespace

std::vector<std::array<double, 4>> read_ball_list(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "", "cannot be read (no such file, or no permission)");
    std::vector<std::array<double, 4>> balls;
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.erase(hash);
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        if (number == 1 && line.find("x_m") != std::string::npos) {
            if (line.find("x_m,y_m,z_m,radius_m") == std::string::npos)
                throw InputError(path, number, "", "a CSV ball list needs the header x_m,y_m,z_m,radius_m");
            continue;
        }
        for (char& ch : line)
            if (ch == ',') ch = ' ';
        std::istringstream row(line);
        std::array<double, 4> b{};
        for (double& v : b)
            if (!(row >> v)) throw InputError(path, number, "", "needs four numbers: x y z radius (metres)");
        std::string extra;
        if (row >> extra) throw InputError(path, number, "", "has more than four values (expected x y z radius)");
        if (!(b[3] > 0.0)) throw InputError(path, number, "", "has a radius that is not > 0");
        balls.push_back(b);
    }
    if (balls.empty()) throw InputError(path, 0, "", "holds no balls");
    return balls;
}

double estimated_ball_count(const VesselSpec& v, double d_min, double d_max) {
    // Solid fraction about 0.64; mean ball volume of diameters uniform by number in [d_min, d_max].
    const double mean_d3 = d_max > d_min ? (std::pow(d_max, 4) - std::pow(d_min, 4)) / (4.0 * (d_max - d_min)) : std::pow(d_min, 3);
    return 0.64 * v.volume_m3() / (std::numbers::pi / 6.0 * mean_d3);
}

std::uint64_t available_memory_bytes() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kb = 0;
    std::string unit;
    while (in >> key >> kb >> unit)
        if (key == "MemAvailable:") return kb * 1024;
    return 0;  // unknown: no check
}

GenesisSpec read_genesis_tables(TableReader& top, const std::string& path, std::string& import_path) {
    GenesisSpec s;
    const toml::table* g = top.table("genesis");
    if (!g) top.fail("genesis", nullptr, "is required: a [genesis] table with the vessel and the ball sizes");
    TableReader r(*g, path, "genesis");
    s.vessel = read_vessel(r);
    s.ball_diameter_min_m = r.number("ball_diameter_min_m", Range::positive());
    s.ball_diameter_max_m = r.number("ball_diameter_max_m", Range::positive());
    if (s.ball_diameter_max_m < s.ball_diameter_min_m)
        r.fail("ball_diameter_max_m", r.node("ball_diameter_max_m"), "must be >= ball_diameter_min_m");
    // Packed in a vessel of the shape's own (the default) or in a box round it and carved (docs/genesis.md).
    s.vessel.carved = r.string_or("packing", "vessel", {"vessel", "block"}) == "block";
    if (s.vessel.smallest_dimension_m() < 4.0 * s.ball_diameter_max_m)
        r.fail("vessel", r.node("vessel"), "is smaller than four of the largest balls across: enlarge it or use smaller balls");
    // Refuse a specimen this machine cannot hold, before any work: genesis needs about kGenesisBytesPerBall.
    {
        const double balls = estimated_ball_count(packing_vessel(s), s.ball_diameter_min_m, s.ball_diameter_max_m);
        const double need = balls * kGenesisBytesPerBall, have = static_cast<double>(available_memory_bytes());
        if (have > 0.0 && need > have) {
            char what[240];
            std::snprintf(what, sizeof what,
                          "makes about %.3g balls, which need about %.3g GB, more than the %.3g GB of memory available: "
                          "use a smaller vessel or larger balls", balls, need * 1e-9, have * 1e-9);
            r.fail("vessel", r.node("vessel"), what);
        }
    }
    // The density as a bulk value (porosity included) or as the balls' own: one of the two keys.
    const bool bulk = r.has("bulk_density_kg_per_m3"), grain = r.has("grain_density_kg_per_m3");
    if (bulk && grain)
        r.fail("grain_density_kg_per_m3", r.node("grain_density_kg_per_m3"),
               "cannot be given with bulk_density_kg_per_m3: give the specimen's bulk density or the balls' grain density, not both");
    if (!bulk && !grain)
        r.fail("bulk_density_kg_per_m3", nullptr,
               "is required (or grain_density_kg_per_m3): the specimen's density, porosity included");
    if (grain) {
        s.grain_density_kg_per_m3 = r.number("grain_density_kg_per_m3", Range::positive());
        s.bulk_density_kg_per_m3 = 0.0;
    } else {
        s.bulk_density_kg_per_m3 = r.number("bulk_density_kg_per_m3", Range::positive());
    }
    s.cloud_porosity = r.number_or("cloud_porosity", 0.35, {0.2, 0.9, false, false});
    s.material_pressure_pa = r.number_or("material_pressure_pa", 1e5, Range::positive());
    s.equilibrium_ratio = r.number_or("equilibrium_ratio", 1e-2, {0.0, 0.1, true, false});
    s.seed = static_cast<std::uint64_t>(r.integer_or("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
    import_path.clear();
    if (const std::string import = r.string_or("import_file", ""); !import.empty()) {
        std::filesystem::path p(import);
        if (p.is_relative()) p = std::filesystem::path(path).parent_path() / p;
        import_path = p.string();
        if (s.vessel.carved)
            r.fail("packing", r.node("packing"), "applies to a packed specimen: an imported ball list is bonded as it is (leave out packing or import_file)");
    }
    r.finish();
    BondedMaterial material = read_bonded_material(top, path);
    material.set_seed(s.seed);
    s.model = material.model;
    s.flat_joint = material.flat_joint;
    s.parallel_bond = material.parallel_bond;
    return s;
}

GenesisSpec parse_genesis_case(const std::string& text, const std::string& path) {
    const toml::table root = parse_toml(text, path);
    TableReader top(root, path, "");
    top.string_or("title", "");
    std::string import;
    GenesisSpec s = read_genesis_tables(top, path, import);
    top.finish();
    if (!import.empty()) s.imported = read_ball_list(import);  // only once every key is valid
    return s;
}

GenesisSpec load_genesis_case(const std::string& path) { return parse_genesis_case(read_file(path), path); }

}  // namespace crushlab
