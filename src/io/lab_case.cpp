#include "io/lab_case.hpp"

#include "core/binary_archive.hpp"

#include <filesystem>

#include "io/genesis_case.hpp"
#include "io/material_tables.hpp"
#include "io/run_directory.hpp"
#include "io/toml_reader.hpp"

namespace crushlab {

GenesisSpec read_genesis_tables(TableReader& top, const std::string& path, std::string& import_path);  // genesis_case.cpp

bool is_lab_case_text(const std::string& text) {
    return text.rfind("[test]", 0) == 0 || text.find("\n[test]") != std::string::npos;
}

LabCase parse_lab_case(const std::string& text, const std::string& path) {
    const toml::table root = parse_toml(text, path);
    TableReader top(root, path, "");
    LabCase c;
    c.path = path;
    c.text_hash = fnv1a(text.data(), text.size());
    c.title = top.string_or("title", "");
    const toml::table* t = top.table("test");
    if (!t) top.fail("test", nullptr, "is required: a [test] table naming the lab test");
    TableReader r(*t, path, "test");
    LabTestSpec& s = c.test;
    const std::string kind = r.string("kind", {"ucs", "brazilian", "ball_plane"});
    s.kind = kind == "ucs" ? LabTestKind::Ucs : kind == "brazilian" ? LabTestKind::Brazilian : LabTestKind::BallPlane;
    const bool ball_plane = s.kind == LabTestKind::BallPlane;
    s.speed_m_per_s = r.number_or("closing_speed_m_per_s", default_closing_speed(s.kind), {0.0, 100.0, true, false});
    s.stop_fraction = r.number_or("stop_fraction", default_stop_fraction(s.kind), {0.0, 1.0, true, true});
    s.stop_min_peak_force_n = r.number_or("stop_min_peak_force_n", 0.0, Range::non_negative());
    s.max_travel_fraction = r.number_or("max_travel_fraction", 0.1, {0.0, 1.0, true, false});
    s.platen_friction = r.number_or("platen_friction", 0.0, Range::non_negative());
    s.platen_modulus_pa = r.number_or("platen_modulus_pa", 0.0, Range::positive());
    s.sample_every_steps = static_cast<std::uint64_t>(r.integer_or("sample_every_steps", 20, 1, 1'000'000));
    if (ball_plane) {
        s.split_mass_fraction = r.number_or("split_mass_fraction", 0.1, {0.0, 0.5, true, false});
        s.split_travel_fraction = r.number_or("split_travel_fraction", 2.0, Range::non_negative());
        s.force_levels_n = r.numbers_or("force_levels_n", {2015.7, 4089.2, 6186.2}, Range::positive());
        s.peak_fractions = r.numbers_or("peak_fractions", {0.288, 0.585, 0.885}, {0.0, 1.0, true, false});
        s.hertz_young_modulus_pa = r.number_or("hertz_young_modulus_pa", 0.0, Range::positive());
        s.hertz_poisson_ratio = r.number_or("hertz_poisson_ratio", 0.0, Range::half_open(0.0, 0.5));
        s.cone_joint_fraction = r.number_or("cone_joint_fraction", s.cone_joint_fraction, {0.0, 1.0, true, false});
        s.cone_max_mass_share = r.number_or("cone_max_mass_share", s.cone_max_mass_share, {0.0, 1.0, true, false});
    } else {
        for (const char* key : {"split_mass_fraction", "split_travel_fraction", "force_levels_n", "peak_fractions",
                                "hertz_young_modulus_pa", "hertz_poisson_ratio", "cone_joint_fraction", "cone_max_mass_share"})
            if (r.has(key)) r.fail(key, r.node(key), "applies to the ball_plane test only");
    }
    std::string specimen = r.string_or("specimen_file", "");
    r.finish();

    SimulationSettings& st = c.settings;
    st.damping = 0.7;
    if (const toml::table* sim = top.table("simulation")) {
        TableReader q(*sim, path, "simulation");
        st.damping = q.number_or("damping", 0.7, Range::half_open(0.0, 1.0));
        st.time_step_factor = q.number_or("time_step_factor", 0.8, {0.0, 1.0, true, false});
        st.fixed_time_step_s = q.number_or("time_step_s", 0.0, Range::positive());
        q.finish();
    }
    if (const toml::table* out = top.table("output")) {
        TableReader q(*out, path, "output");
        c.vtk = q.boolean_or("vtk", true);
        c.plots = q.boolean_or("plots", true);
        c.checkpoint_every_s = q.number_or("checkpoint_every_s", 300.0, Range::non_negative());
        c.checkpoint_every_steps = static_cast<std::uint64_t>(q.integer_or("checkpoint_every_steps", 0, 0, std::int64_t{1} << 62));
        q.finish();
    }
    const bool has_genesis = top.has("genesis");
    std::string import;
    if (!specimen.empty()) {
        if (has_genesis)
            top.fail("genesis", top.node("genesis"), "cannot be given with test.specimen_file: the specimen file is the packing");
        if (const toml::table* fj = top.table("flat_joint")) {
            // Only the material: the joint geometry (λ, rings, sectors, g_i, fractions, gaps) is the specimen's.
            TableReader m(*fj, path, "flat_joint");
            std::string allowed;  // the material rows, for the message
            for (const FlatJointParameter& q : flat_joint_parameters()) {
                if (!q.material) continue;
                allowed += (allowed.empty() ? "" : ", ") + std::string(q.key);
                if (m.has(q.key)) c.material.values.emplace_back(&q, m.number(q.key, Range{q.lo, q.hi, q.lo_open, q.hi_open}));
            }
            FlatJointParams choices;
            read_joint_run_choices(m, choices);
            c.deletion_rule = choices.deletion_rule;
            c.element_origin = choices.element_origin;
            for (auto&& [k, v] : *fj) {
                const FlatJointParameter* q = flat_joint_parameter(std::string(k.str()));
                if (!q || !(q->material || q->kind == FlatJointParameter::Kind::Choice))
                    throw InputError(path, static_cast<int>(v.source().begin.line), "flat_joint." + std::string(k.str()),
                                     "cannot be given with test.specimen_file: beside a specimen file, [flat_joint] may "
                                     "only override the material (" + allowed + ") and the run's "
                                     "choices (deletion_rule, element_origin); the joint geometry is the specimen's");
            }
        }
        if (const toml::table* pb = top.table("parallel_bond")) {
            if (top.has("flat_joint"))
                top.fail("parallel_bond", top.node("parallel_bond"), "cannot be combined with [flat_joint]: a specimen is bonded by one model");
            TableReader m(*pb, path, "parallel_bond");
            std::string allowed;
            for (const ParallelBondParameter& q : parallel_bond_parameters()) {
                if (!q.material) continue;
                allowed += (allowed.empty() ? "" : ", ") + std::string(q.key);
                if (m.has(q.key)) c.material.bond_values.emplace_back(&q, m.number(q.key, Range{q.lo, q.hi, q.lo_open, q.hi_open}));
            }
            for (auto&& [k, v] : *pb) {
                const ParallelBondParameter* q = parallel_bond_parameter(std::string(k.str()));
                if (!q || !q->material)
                    throw InputError(path, static_cast<int>(v.source().begin.line), "parallel_bond." + std::string(k.str()),
                                     "cannot be given with test.specimen_file: beside a specimen file, [parallel_bond] may "
                                     "only override the bond material (" + allowed + "); the bonds' geometry and linear part "
                                     "are the specimen's");
            }
        }
        std::filesystem::path p(specimen);
        if (p.is_relative()) p = std::filesystem::path(path).parent_path() / p;
        c.specimen_file = p.string();
    } else {
        if (!has_genesis) top.fail("genesis", nullptr, "is required unless test.specimen_file names a specimen (.clb)");
        c.genesis = read_genesis_tables(top, path, import);
        c.deletion_rule = c.genesis->flat_joint.deletion_rule;
        c.element_origin = c.genesis->flat_joint.element_origin;
    }
    top.finish();
    if (c.genesis) {
        if (c.genesis->vessel.shape != lab_test_vessel(s.kind))
            throw InputError(path, static_cast<int>(root.at_path("genesis.vessel").node()->source().begin.line), "genesis.vessel",
                             std::string("must be \"") + lab_test_vessel_name(s.kind) +
                                 "\" for the " + lab_test_name(s.kind) + " test");
        if (!import.empty()) c.genesis->imported = read_ball_list(import);  // only once every key is valid
    }
    return c;
}

FlatJointParams MaterialOverride::applied_to(FlatJointParams p) const {
    for (const auto& [q, v] : values) q->set(p, v);
    return p;
}

ParallelBondSetup MaterialOverride::applied_to(ParallelBondSetup p) const {
    for (const auto& [q, v] : bond_values) q->set(p, v);
    return p;
}

LabCase load_lab_case(const std::string& path) { return parse_lab_case(read_file(path), path); }

}  // namespace crushlab
