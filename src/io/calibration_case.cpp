#include "io/calibration_case.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "calibration/design.hpp"
#include "calibration/runs_table.hpp"
#include "io/calibration_files.hpp"
#include "core/error.hpp"
#include "io/lab_case.hpp"
#include "io/material_tables.hpp"
#include "io/run_directory.hpp"
#include "io/toml_reader.hpp"

namespace crushlab {
namespace fs = std::filesystem;
using namespace calibration_detail;

bool CalibrationSpec::packing_independent() const {
    return std::all_of(factors.begin(), factors.end(), [](const CalibrationFactor& f) { return is_material_key(f.key); });
}

CalibrationSpec parse_calibration(const std::string& text, const std::string& path,
                                  const std::function<std::string(const std::string& test)>& paper_base) {
    const toml::table root = parse_toml(text, path);
    TableReader top(root, path, "");
    CalibrationSpec c;
    c.path = path;
    c.text = text;
    c.title = top.string_or("title", "");

    if (const toml::table* d = top.table("design")) {
        TableReader r(*d, path, "design");
        c.design = r.string_or("array", "L27", orthogonal_array_names());
        c.alpha = r.number_or("alpha", 0.05, {0.0, 1.0, true, true});
        c.reuse_specimens = r.boolean_or("reuse_specimens", true);
        if (r.has("seeds")) {
            const auto seeds = r.numbers_or("seeds", {}, Range::non_negative());
            if (seeds.empty()) r.fail("seeds", r.node("seeds"), "must hold at least one seed");
            c.seeds.clear();
            for (double s : seeds) {
                if (s != std::floor(s) || s > 9e15) r.fail("seeds", r.node("seeds"), "must be whole numbers >= 0");
                if (std::find(c.seeds.begin(), c.seeds.end(), static_cast<std::uint64_t>(s)) != c.seeds.end())
                    r.fail("seeds", r.node("seeds"), "holds a seed twice");
                c.seeds.push_back(static_cast<std::uint64_t>(s));
            }
        }
        if (r.has("tests")) {
            c.tests = r.strings_or("tests");
            if (c.tests.empty()) r.fail("tests", r.node("tests"), "must name at least one of \"ucs\", \"brazilian\"");
            for (const auto& t : c.tests)
                if (t != "ucs" && t != "brazilian")
                    r.fail("tests", r.node("tests"), "may hold \"ucs\" and \"brazilian\" (got \"" + t + "\")");
        }
        r.finish();
    }

    // The base cases: the built-in paper cases unless a file is named (relative to the calibration file).
    std::map<std::string, std::string> base_file;
    const toml::table* base_material = nullptr;  // [base.flat_joint] or [base.parallel_bond]
    std::string base_table, material_file;
    if (const toml::table* b = top.table("base")) {
        TableReader r(*b, path, "base");
        for (const char* t : {"ucs", "brazilian"}) {
            const std::string f = r.string_or(t, "");
            if (!f.empty()) base_file[t] = f;
        }
        if (const std::string f = r.string_or("material", ""); !f.empty()) {
            fs::path p(f);
            if (p.is_relative()) p = fs::path(path).parent_path() / p;
            material_file = p.string();
            load_material_file(material_file);  // its errors name it, before any base is read
        }
        const toml::table* fj = r.table("flat_joint");
        const toml::table* pb = r.table("parallel_bond");
        if (fj && pb) r.fail("parallel_bond", r.node("parallel_bond"), "cannot be combined with [base.flat_joint]: one model's material");
        base_material = fj ? fj : pb;
        base_table = fj ? "flat_joint" : "parallel_bond";
        r.finish();
        if (fj) {
            TableReader m(*fj, path, "base.flat_joint");
            for (const FlatJointParameter& q : flat_joint_parameters())
                if (q.material && m.has(q.key)) m.number(q.key, Range{q.lo, q.hi, q.lo_open, q.hi_open});
            m.finish();
        }
        if (pb) {
            TableReader m(*pb, path, "base.parallel_bond");
            for (const ParallelBondParameter& q : parallel_bond_parameters())
                if (q.material && m.has(q.key)) m.number(q.key, Range{q.lo, q.hi, q.lo_open, q.hi_open});
            m.finish();
        }
    }
    std::map<std::string, double> sizes;
    if (const toml::table* s = top.table("specimen")) {
        TableReader r(*s, path, "specimen");
        for (const char* k : {"ucs_diameter_m", "ucs_height_m", "brazilian_diameter_m", "brazilian_height_m"})
            if (r.has(k)) sizes[k] = r.number(k, Range::positive());
        r.finish();
    }
    for (const std::string& t : {std::string("ucs"), std::string("brazilian")}) {
        std::string base;
        if (base_file.count(t)) {
            fs::path p(base_file[t]);
            if (p.is_relative()) p = fs::path(path).parent_path() / p;
            if (!fs::is_regular_file(p))
                throw InputError(path, 0, "base." + t, p.string() + " is not a case file (no such regular file)");
            base = read_file(p.string());
            c.base_name[t] = p.string();
        } else {
            base = paper_base(t);
            c.base_name[t] = "built-in examples/gypsum/" + t + ".toml";
        }
        if (!material_file.empty()) {
            base = case_with_material(base, c.base_name[t], read_file(material_file), material_file);
        }
        // Apply [specimen] sizes and [base.flat_joint] or [base.parallel_bond] now, so that every later check
        // sees the real base.
        toml::table b = parse_toml(base, c.base_name[t]);
        if (!b.get_as<toml::table>("genesis") || !(b.get_as<toml::table>("flat_joint") || b.get_as<toml::table>("parallel_bond")))
            throw InputError(path, 0, "base." + t, c.base_name[t] + " must build its specimen ([genesis] and [flat_joint] or [parallel_bond])");
        if (base_material && !b.get_as<toml::table>(base_table))
            throw InputError(path, 0, "base." + base_table, "sets a " + base_table + " material, and " + c.base_name[t] +
                                                               " is bonded by the other model");
        for (const char* dim : {"diameter_m", "height_m"})
            if (const auto it = sizes.find(t + "_" + dim); it != sizes.end()) set_number(b, std::string("genesis.") + dim, it->second, false);
        if (base_material)
            for (auto&& [k, v] : *base_material) set_number(b, base_table + "." + std::string(k.str()), *v.value<double>(), false);
        std::ostringstream os;
        os << b;
        c.base_text[t] = os.str();
        const LabCase lc = parse_lab_case(c.base_text[t], c.base_name[t]);  // refuses a bad base now
        if (lab_test_name(lc.test.kind) != t)
            throw InputError(path, 0, "base." + t, c.base_name[t] + " is not a " + t + " case");
    }

    const OrthogonalArray array = orthogonal_array(c.design);
    const auto factors = top.tables("factor");
    if (factors.empty()) top.fail("factor", nullptr, "is required: one [[factor]] table per factor (key, levels)");
    if (factors.size() > array.columns())
        top.fail("factor", top.node("factor"), "has " + std::to_string(factors.size()) + " factors, more than the " +
                                                   std::to_string(array.columns()) + " columns of design " + c.design +
                                                   (c.design == "L27" ? "" : " (L27 takes 6, L18 7, L9 4)"));
    const toml::table base_ucs = parse_toml(c.base_text["ucs"], c.base_name["ucs"]);
    for (std::size_t i = 0; i < factors.size(); ++i) {
        TableReader r(*factors[i], path, "factor[" + std::to_string(i) + "]");
        CalibrationFactor f;
        f.key = r.string("key");
        const toml::node* at = base_ucs.at_path(f.key).node();
        if (!at || !at->is_number())
            r.fail("key", r.node("key"), "'" + f.key + "' is not a number key of the base case (a factor is a case-file key path, "
                                         "e.g. flat_joint.effective_modulus_pa)");
        for (const auto& other : c.factors)
            if (other.key == f.key) r.fail("key", r.node("key"), "'" + f.key + "' is a factor twice");
        f.integer = at->is_integer();
        f.label = r.string_or("label", split_path(f.key).back());
        f.levels = r.numbers_or("levels", {}, Range::any());
        if (f.levels.size() != 3)
            r.fail("levels", r.node("levels"), "must hold 3 values (the design is three-level), got " + std::to_string(f.levels.size()));
        for (double v : f.levels)
            if (!(v > 0)) r.fail("levels", r.node("levels"), "must be > 0 (the fit works on logarithms)");
        const auto [lo, hi] = std::minmax_element(f.levels.begin(), f.levels.end());
        f.fit_min = r.number_or("fit_min", *lo / 2, Range::positive());
        f.fit_max = r.number_or("fit_max", f.key.ends_with(".bond_friction_angle_deg") ? std::min(*hi * 2, 80.0) : *hi * 2,
                                Range::positive());
        if (f.fit_max <= f.fit_min) r.fail("fit_max", r.node("fit_max"), "must be > fit_min");
        r.finish();
        c.factors.push_back(f);
    }

    // Targets: those [targets] lists, or without it the paper's laboratory Table 1 for every response the
    // tests measure; tolerances 2 %, and ±0.01 for ν.
    const std::vector<double> lab{41.49e6, 7.17e9, 0.31, 2.84e6};
    const std::vector<double> tol{0.02, 0.02, 0.01, 0.02};
    const toml::table* tt = top.table("targets");
    std::optional<TableReader> tr;
    if (tt) tr.emplace(*tt, path, "targets");
    for (std::size_t k = 0; k < calibration_responses().size(); ++k) {
        const std::string& name = calibration_responses()[k];
        const std::string tk = name == "poisson_ratio" ? "poisson_ratio_tolerance" : name.substr(0, name.rfind('_')) + "_tolerance";
        if (tr && !tr->has(name)) {
            if (tr->has(tk)) tr->fail(tk, tr->node(tk), "is given without the target " + name);
            continue;
        }
        const bool measured = std::find(c.tests.begin(), c.tests.end(), test_of_response(name)) != c.tests.end();
        if (!measured) {
            if (tr) tr->fail(name, tr->node(name), "is not measured by the tests of [design] (" + test_of_response(name) + " is needed)");
            continue;
        }
        c.target_keys.push_back(name);
        c.absolute.push_back(name == "poisson_ratio");
        c.target_values.push_back(tr ? tr->number(name, Range::positive()) : lab[k]);
        c.tolerances.push_back(tr ? tr->number_or(tk, tol[k], Range::positive()) : tol[k]);
    }
    if (tr) tr->finish();
    if (const toml::table* f = top.table("fit")) {
        TableReader r(*f, path, "fit");
        c.fit_max_runs = static_cast<int>(r.integer_or("max_runs", 16, 1, 1000));
        for (const char* key : {"seeds", "confirm_seeds"}) {
            if (!r.has(key)) continue;
            auto& list = std::string(key) == "seeds" ? c.fit_seeds : c.confirm_seeds;
            list.clear();
            for (double s : r.numbers_or(key, {}, Range::non_negative())) {
                if (s != std::floor(s) || s > 9e15) r.fail(key, r.node(key), "must be whole numbers >= 0");
                list.push_back(static_cast<std::uint64_t>(s));
            }
            if (list.empty()) r.fail(key, r.node(key), "must hold at least one seed");
        }
        r.finish();
    }
    top.finish();
    return c;
}

}  // namespace crushlab
