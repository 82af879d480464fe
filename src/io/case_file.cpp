#include "io/case_file.hpp"

#include "core/binary_archive.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "contact/flat_joint_parameters.hpp"
#include "contact/parallel_bond_parameters.hpp"
#include "io/material_tables.hpp"
#include "io/run_directory.hpp"
#include "io/toml_reader.hpp"

namespace crushlab {
namespace {

void read_simulation(TableReader r, CaseConfig& c) {
    SimulationSettings& s = c.settings;
    const bool has_steps = r.has("steps"), has_duration = r.has("duration_s");
    if (has_steps == has_duration)
        r.fail(has_steps ? "duration_s" : "steps", nullptr,
               "give exactly one of 'steps' (an integer >= 1) and 'duration_s' (a time > 0)");
    c.stop.steps = static_cast<std::uint64_t>(r.integer_or("steps", 0, 1, std::int64_t{1} << 50));
    c.stop.duration_s = r.number_or("duration_s", 0.0, Range::positive());
    s.fixed_time_step_s = r.number_or("time_step_s", 0.0, Range::positive());
    s.time_step_factor = r.number_or("time_step_factor", 0.8, {0.0, 1.0, true, false});
    s.damping = r.number_or("damping", 0.0, Range::half_open(0.0, 1.0));
    s.gravity_m_per_s2 = r.vec3_or("gravity_m_per_s2", {});
    s.skin_m = r.number_or("skin_m", 0.0, Range::non_negative());
    r.finish();
}

}  // namespace

void read_linear(TableReader r, LinearParams& p) {
    p.effective_modulus_pa = r.number("effective_modulus_pa", Range::positive());
    p.stiffness_ratio = r.number_or("stiffness_ratio", 1.0, Range::positive());
    p.friction = r.number_or("friction", 0.0, Range::non_negative());
    r.finish();
}

/// One [flat_joint] key read into p as its row of the parameter table allows.
void read_flat_joint_parameter(TableReader& r, const FlatJointParameter& q, FlatJointParams& p) {
    using K = FlatJointParameter::Kind;
    switch (q.kind) {
        case K::Real: {
            const Range range{q.lo, q.hi, q.lo_open, q.hi_open};
            const double fallback = q.default_from ? flat_joint_parameter(q.default_from)->get(p) : q.default_value;
            q.set(p, q.required ? r.number(q.key, range) : r.number_or(q.key, fallback, range));
            break;
        }
        case K::Integer: {
            const auto lo = static_cast<std::int64_t>(q.lo);
            const std::int64_t hi = std::isinf(q.hi) ? std::numeric_limits<std::int64_t>::max() : static_cast<std::int64_t>(q.hi);
            q.set_whole(p, q.required ? r.integer(q.key, lo, hi) : r.integer_or(q.key, static_cast<std::int64_t>(q.default_value), lo, hi));
            break;
        }
        case K::Choice: {
            std::vector<std::string> allowed;
            std::stringstream all(q.choices);
            for (std::string c; std::getline(all, c, '|');) allowed.push_back(c);
            const std::string v = r.string_or(q.key, allowed[static_cast<std::size_t>(q.default_value)], allowed);
            q.set(p, static_cast<double>(std::find(allowed.begin(), allowed.end(), v) - allowed.begin()));
            break;
        }
    }
}

void read_joint_run_choices(TableReader& r, FlatJointParams& p) {
    for (const char* key : {"deletion_rule", "element_origin"}) read_flat_joint_parameter(r, *flat_joint_parameter(key), p);
}

FlatJointParams read_flat_joint_table(TableReader r) {
    FlatJointParams p;
    for (const FlatJointParameter& q : flat_joint_parameters()) read_flat_joint_parameter(r, q, p);
    if (p.bonded_fraction + p.gapped_fraction > 1.0 + 1e-12)
        r.fail("gapped_fraction", r.node("gapped_fraction"), "bonded_fraction + gapped_fraction must be <= 1 (the rest are slit joints)");
    r.finish();
    return p;
}

ParallelBondSetup read_parallel_bond_table(TableReader r) {
    ParallelBondSetup p;
    using K = ParallelBondParameter::Kind;
    for (const ParallelBondParameter& q : parallel_bond_parameters()) {
        if (q.kind == K::Real) {
            const Range range{q.lo, q.hi, q.lo_open, q.hi_open};
            q.set(p, q.required ? r.number(q.key, range) : r.number_or(q.key, q.default_value, range));
        } else {
            const auto lo = static_cast<std::int64_t>(q.lo);
            const std::int64_t hi = std::isinf(q.hi) ? std::numeric_limits<std::int64_t>::max() : static_cast<std::int64_t>(q.hi);
            q.set_whole(p, q.required ? r.integer(q.key, lo, hi) : r.integer_or(q.key, static_cast<std::int64_t>(q.default_value), lo, hi));
        }
    }
    r.finish();
    return p;
}

BondedMaterial read_bonded_material(TableReader& top, const std::string& path) {
    BondedMaterial m;
    const toml::table* fj = top.table("flat_joint");
    const toml::table* pb = top.table("parallel_bond");
    if (fj && pb) top.fail("parallel_bond", top.node("parallel_bond"), "cannot be combined with [flat_joint]: a specimen is bonded by one model");
    if (!fj && !pb)
        top.fail("flat_joint", nullptr, "is required: the [flat_joint] material that bonds the specimen (or [parallel_bond] with [linear])");
    if (fj) {
        m.model = BondedModel::FlatJoint;
        m.flat_joint = read_flat_joint_table(TableReader(*fj, path, "flat_joint"));
        if (top.has("linear"))
            top.fail("linear", top.node("linear"), "cannot be given with [flat_joint]: the unbonded contacts take the flat joint's E*, kappa*, mu");
        return m;
    }
    m.model = BondedModel::ParallelBond;
    m.parallel_bond = read_parallel_bond_table(TableReader(*pb, path, "parallel_bond"));
    const toml::table* linear = top.table("linear");
    if (!linear)
        top.fail("linear", nullptr, "is required with [parallel_bond] (it is the bonds' linear part): a [linear] table with at least "
                                    "'effective_modulus_pa'");
    LinearParams l;
    read_linear(TableReader(*linear, path, "linear"), l);
    m.parallel_bond.law.effective_modulus_pa = l.effective_modulus_pa;
    m.parallel_bond.law.stiffness_ratio = l.stiffness_ratio;
    m.parallel_bond.law.friction = l.friction;
    return m;
}

BondedMaterial load_material_file(const std::string& path) {
    const toml::table root = parse_toml(read_file(path), path);
    TableReader top(root, path, "");
    BondedMaterial m = read_bonded_material(top, path);
    top.string_or("title", "");
    top.finish();
    return m;
}

std::string case_with_material(const std::string& case_text, const std::string& case_name, const std::string& material_text,
                               const std::string& material_path) {
    toml::table c = parse_toml(case_text, case_name);
    const toml::table m = parse_toml(material_text, material_path);
    for (const char* t : {"flat_joint", "parallel_bond", "linear"}) {
        c.erase(t);
        if (const toml::table* from = m.get_as<toml::table>(t)) c.insert(t, *from);
    }
    std::ostringstream os;
    os << "# The material of " << material_path << " in place of the case's own (" << case_name << ").\n" << c << "\n";
    return os.str();
}

namespace {

CloudSpec read_packing(TableReader r) {
    CloudSpec p;
    p.count = static_cast<std::size_t>(r.integer("balls", 1, 10'000'000));
    p.diameter_min_m = r.number("diameter_min_m", Range::positive());
    p.diameter_max_m = r.number("diameter_max_m", Range::positive());
    if (p.diameter_max_m < p.diameter_min_m)
        r.fail("diameter_max_m", r.node("diameter_max_m"), "must be >= diameter_min_m (" +
               std::to_string(p.diameter_min_m) + ")");
    p.density_kg_per_m3 = r.number("density_kg_per_m3", Range::positive());
    p.box_min_m = r.vec3("region_min_m");
    p.box_max_m = r.vec3("region_max_m");
    for (int k = 0; k < 3; ++k)
        if (p.box_max_m[k] - p.box_min_m[k] < p.diameter_max_m)
            r.fail("region_max_m", r.node("region_max_m"),
                   "must exceed region_min_m by at least diameter_max_m in every component");
    p.seed = static_cast<std::uint64_t>(r.integer_or("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
    r.finish();
    return p;
}

BallSpec read_ball(TableReader r) {
    BallSpec b;
    b.id = static_cast<std::uint64_t>(r.integer("id", 0, std::numeric_limits<std::int64_t>::max()));
    b.position_m = r.vec3("position_m");
    b.radius_m = r.number("radius_m", Range::positive());
    b.density_kg_per_m3 = r.number("density_kg_per_m3", Range::positive());
    b.velocity_m_per_s = r.vec3_or("velocity_m_per_s", {});
    b.spin_rad_per_s = r.vec3_or("spin_rad_per_s", {});
    b.applied_force_n = r.vec3_or("applied_force_n", {});
    b.applied_moment_n_m = r.vec3_or("applied_moment_n_m", {});
    if (const toml::table* t = r.table("prescribed")) {
        TableReader p(*t, r.file(), r.key_path("prescribed"));
        static const char* names[6] = {"velocity_x_m_per_s", "velocity_y_m_per_s", "velocity_z_m_per_s",
                                       "spin_x_rad_per_s",   "spin_y_rad_per_s",   "spin_z_rad_per_s"};
        for (int k = 0; k < 6; ++k) {
            if (!p.has(names[k])) {
                p.node(names[k]);
                continue;
            }
            const double v = p.number(names[k], Range::any());
            if (k < 3) b.velocity_m_per_s[k] = v; else b.spin_rad_per_s[k - 3] = v;
            b.fixed |= static_cast<std::uint8_t>(1u << k);
        }
        p.finish();
    }
    if (const toml::table* t = r.table("rigid_rotation")) {
        TableReader p(*t, r.file(), r.key_path("rigid_rotation"));
        RigidRotation rot;
        rot.axis = p.direction("axis");
        rot.point_m = p.vec3("point_m");
        rot.rate_rad_per_s = p.number("rate_rad_per_s", Range::any());
        rot.start_position_m = b.position_m;
        rot.start_time_s = 0.0;
        p.finish();
        if (b.fixed) r.fail("rigid_rotation", r.node("rigid_rotation"), "cannot be combined with 'prescribed'");
        b.rotation = rot;
    }
    r.finish();
    return b;
}

Wall read_wall(TableReader r) {
    Wall w;
    w.name = r.string("name");
    if (w.name.empty() || w.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
        r.fail("name", r.node("name"), "must be a non-empty name of lower-case letters, digits and '_'");
    const std::string shape = r.string_or("shape", "plane", {"plane", "rectangle", "disk", "cylinder", "sphere"});
    w.shape = shape == "plane"       ? WallShape::Plane
              : shape == "rectangle" ? WallShape::Rectangle
              : shape == "disk"      ? WallShape::Disk
              : shape == "cylinder"  ? WallShape::Cylinder
                                     : WallShape::Sphere;
    w.point_m = r.vec3("point_m");
    w.normal = w.shape == WallShape::Sphere ? Vec3{0, 0, 1} : r.direction("normal");
    if (w.shape == WallShape::Rectangle) {
        const toml::node* at = r.node("axis_u");
        Vec3 u = r.direction("axis_u");
        u = u - w.normal * dot(u, w.normal);
        if (norm(u) < 1e-9) r.fail("axis_u", at, "must not be parallel to the normal");
        w.axis_u = normalized(u);
        w.half_extent_u_m = r.number("half_extent_u_m", Range::positive());
        w.half_extent_v_m = r.number("half_extent_v_m", Range::positive());
    }
    if (w.shape == WallShape::Disk || w.shape == WallShape::Cylinder || w.shape == WallShape::Sphere)
        w.radius_m = r.number("radius_m", Range::positive());
    w.velocity_m_per_s = r.vec3_or("velocity_m_per_s", {});
    w.stress_free_start = r.boolean_or("stress_free_start", false);
    w.friction = r.number_or("friction", -1.0, Range::non_negative());
    w.effective_modulus_pa = r.number_or("effective_modulus_pa", -1.0, Range::positive());
    r.finish();
    return w;
}

void read_output(TableReader r, CaseConfig& c, const std::set<std::string>& walls,
                 const std::set<std::uint64_t>& ball_ids, std::uint64_t generated_first, std::uint64_t generated_last) {
    const toml::node* history_node = r.has("history") ? r.node("history") : nullptr;
    const std::vector<std::string> items =
        history_node ? r.strings_or("history") : std::vector<std::string>{"step", "time", "kinetic_energy"};
    static const std::map<std::string, HistoryItem::Kind> plain = {
        {"step", HistoryItem::Kind::Step}, {"time", HistoryItem::Kind::Time},
        {"time_step", HistoryItem::Kind::TimeStep}, {"kinetic_energy", HistoryItem::Kind::KineticEnergy},
        {"elastic_energy", HistoryItem::Kind::ElasticEnergy}, {"contacts", HistoryItem::Kind::Contacts},
        {"cracks", HistoryItem::Kind::Cracks}, {"bonded_elements", HistoryItem::Kind::BondedElements},
        {"joints_deleted", HistoryItem::Kind::JointsDeleted}};
    static const std::map<std::string, HistoryItem::Kind> wall_kinds = {
        {"wall_force", HistoryItem::Kind::WallForce}, {"wall_position", HistoryItem::Kind::WallPosition}};
    static const std::map<std::string, HistoryItem::Kind> ball_kinds = {
        {"ball_contact_force", HistoryItem::Kind::BallContactForce},
        {"ball_contact_moment", HistoryItem::Kind::BallContactMoment},
        {"ball_position", HistoryItem::Kind::BallPosition}, {"ball_velocity", HistoryItem::Kind::BallVelocity}};
    const std::string allowed =
        "step, time, time_step, kinetic_energy, elastic_energy, contacts, cracks, bonded_elements, joints_deleted, "
        "wall_force:<wall name>, "
        "wall_position:<wall name>, ball_contact_force:<ball id>, ball_contact_moment:<ball id>, ball_position:<ball id>, "
        "ball_velocity:<ball id>";
    for (const std::string& item : items) {
        HistoryItem h;
        const auto colon = item.find(':');
        const std::string head = item.substr(0, colon);
        const std::string arg = colon == std::string::npos ? "" : item.substr(colon + 1);
        if (colon == std::string::npos && plain.count(head)) {
            h.kind = plain.at(head);
        } else if (colon != std::string::npos && wall_kinds.count(head)) {
            if (!walls.count(arg)) r.fail("history", history_node, "names wall '" + arg + "', which the case does not define");
            h.kind = wall_kinds.at(head);
            h.wall = arg;
        } else if (colon != std::string::npos && ball_kinds.count(head)) {
            std::uint64_t id = 0;
            try {
                std::size_t used = 0;
                id = std::stoull(arg, &used);
                if (used != arg.size()) throw std::invalid_argument(arg);
            } catch (const std::exception&) {
                r.fail("history", history_node, "'" + item + "': the ball id must be an integer");
            }
            if (!ball_ids.count(id) && !(id >= generated_first && id <= generated_last))
                r.fail("history", history_node, "names ball " + arg + ", which the case does not define");
            h.kind = ball_kinds.at(head);
            h.ball = id;
        } else {
            r.fail("history", history_node, "has unknown item '" + item + "' (allowed: " + allowed + ")");
        }
        c.output.history.push_back(h);
    }
    c.output.history_every_steps = static_cast<std::uint64_t>(r.integer_or("history_every_steps", 100, 1, std::int64_t{1} << 50));
    c.output.vtk_every_steps = static_cast<std::uint64_t>(r.integer_or("vtk_every_steps", 0, 0, std::int64_t{1} << 50));
    c.output.vtk = r.boolean_or("vtk", true);
    c.output.load_wall = r.string_or("load_wall", "");
    if (!c.output.load_wall.empty() && !walls.count(c.output.load_wall))
        r.fail("load_wall", r.node("load_wall"), "names wall '" + c.output.load_wall + "', which the case does not define");
    c.output.checkpoint_every_s = r.number_or("checkpoint_every_s", 300.0, Range::non_negative());
    c.output.checkpoint_every_steps = static_cast<std::uint64_t>(r.integer_or("checkpoint_every_steps", 0, 0, std::int64_t{1} << 62));
    r.finish();
}

}  // namespace

CaseConfig parse_case(const std::string& text, const std::string& path) {
    const toml::table root = parse_toml(text, path);
    CaseConfig c;
    c.path = path;
    c.text_hash = fnv1a(text.data(), text.size());
    TableReader r(root, path, "");
    c.title = r.string_or("title", "");
    const toml::table* sim = r.table("simulation");
    if (!sim) r.fail("simulation", nullptr, "is required: a [simulation] table with 'steps' or 'duration_s'");
    read_simulation(TableReader(*sim, path, "simulation"), c);
    if (const toml::table* fj = r.table("flat_joint")) {
        c.flat_joint = read_flat_joint_table(TableReader(*fj, path, "flat_joint"));
        // The unbonded contacts default to the flat joint's E*, κ*, μ (as in the paper).
        c.settings.linear = {c.flat_joint->effective_modulus_pa, c.flat_joint->stiffness_ratio, c.flat_joint->friction};
    }
    if (const toml::table* pb = r.table("parallel_bond")) {
        if (c.flat_joint)
            r.fail("parallel_bond", nullptr, "cannot be combined with [flat_joint]: a case bonds its balls with one model");
        c.parallel_bond = read_parallel_bond_table(TableReader(*pb, path, "parallel_bond"));
    }
    const toml::table* linear = r.table("linear");
    if (!linear && !c.flat_joint)
        r.fail("linear", nullptr,
               c.parallel_bond ? "is required with [parallel_bond] (it is the bonds' linear part): a [linear] table with at "
                                 "least 'effective_modulus_pa'"
                               : "is required without [flat_joint]: a [linear] table with at least 'effective_modulus_pa'");
    if (linear) read_linear(TableReader(*linear, path, "linear"), c.settings.linear);

    std::set<std::uint64_t> ids;
    std::uint64_t max_id = 0;
    for (const toml::table* t : r.tables("balls")) {
        TableReader br(*t, path, "balls[" + std::to_string(c.balls.size()) + "]");
        BallSpec b = read_ball(br);
        if (!ids.insert(b.id).second) br.fail("id", br.node("id"), "repeats ball id " + std::to_string(b.id) + "; ids must be unique");
        max_id = std::max(max_id, b.id);
        c.balls.push_back(b);
    }
    std::uint64_t gen_first = 1, gen_last = 0;
    if (const toml::table* p = r.table("packing")) {
        c.packing = read_packing(TableReader(*p, path, "packing"));
        c.packing->first_id = ids.empty() ? 1 : max_id + 1;
        gen_first = c.packing->first_id;
        gen_last = gen_first + c.packing->count - 1;
    }
    if (c.balls.empty() && !c.packing) r.fail("balls", nullptr, "the case has no balls: give [[balls]] or [packing]");
    std::set<std::string> wall_names;
    for (const toml::table* t : r.tables("walls")) {
        TableReader wr(*t, path, "walls[" + std::to_string(c.walls.size()) + "]");
        Wall w = read_wall(wr);
        if (!wall_names.insert(w.name).second) wr.fail("name", wr.node("name"), "repeats wall name '" + w.name + "'; names must be unique");
        c.walls.push_back(w);
    }
    const toml::table* out = r.table("output");
    toml::table empty;
    read_output(TableReader(out ? *out : empty, path, "output"), c, wall_names, ids, gen_first, gen_last);
    r.finish();
    return c;
}

CaseConfig load_case(const std::string& path) { return parse_case(read_file(path), path); }

}  // namespace crushlab
