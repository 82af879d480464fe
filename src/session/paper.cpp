#include "session/paper.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "session/run_analysis.hpp"
#include "session/embedded.hpp"
#include "session/progress.hpp"
#include "session/run_lab.hpp"
#include "session/slurm_executor.hpp"
#include "core/error.hpp"
#include "io/genesis_case.hpp"
#include "io/lab_case.hpp"
#include "io/material_tables.hpp"
#include "io/run_directory.hpp"

namespace crushlab {
namespace {

const char* const kTests[] = {"ucs", "brazilian", "ball_plane"};

/// Replaces the one line that starts with `key =` in text (the quick specimens' sizes).
std::string replace_line(std::string text, const std::string& key, const std::string& value) {
    const std::string head = "\n" + key + " = ";
    const auto at = text.find(head);
    if (at == std::string::npos) throw std::logic_error("paper case without " + key);
    const auto end = text.find('\n', at + 1);
    return text.replace(at + 1, end - at - 1, key + " = " + value);
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

double num(const nlohmann::json& j, const char* key) { return j.contains(key) ? j[key].get<double>() : 0.0; }

}  // namespace

std::string paper_case_text(const std::string& test, bool quick, std::uint64_t seed) {
    std::string text = embedded_file("examples/gypsum/" + test + ".toml");
    if (text.empty()) throw std::logic_error("no embedded case for " + test);
    if (seed != 0) text = replace_line(text, "seed", std::to_string(seed));
    if (!quick) return text;
    // Quick: the same material and rules on small specimens (L/d about 12–16), not comparable with the paper.
    const std::string note = "# QUICK VARIANT written by `crushlab paper --quick`: small specimen, not comparable with the paper.\n";
    if (test == "ucs") {
        text = replace_line(text, "diameter_m", "0.016");
        text = replace_line(text, "height_m", "0.032");
    } else if (test == "brazilian") {
        text = replace_line(text, "diameter_m", "0.02");
        text = replace_line(text, "height_m", "0.01");
    } else {
        text = replace_line(text, "diameter_m", "0.02");
        // On the 20 mm sphere the force imbalance sits at a floor of 4-9 % from 0.05 m/s down (the breaks' own
        // waves) and halving passes at every speed: 0.05 m/s, a fifth of the full-size case's steps
        // (docs/validation.md, "Ball-plane - 20 mm sphere").
        text = replace_line(text, "closing_speed_m_per_s", "0.05");
    }
    return note + text;
}

std::string paper_report(const std::vector<PaperSeedRun>& runs, const nlohmann::json& t, bool quick, bool plots) {
    if (runs.empty()) throw std::logic_error("paper_report without runs");
    const bool many = runs.size() > 1;
    const nlohmann::json& t4 = t["numerical_table4"];
    const nlohmann::json& t1 = t["laboratory_table1"];
    const nlohmann::json& bpn = t["ball_plane_numerical"];
    const nlohmann::json& bpl = t["ball_plane_laboratory"];
    // A figure of every run and, with several seeds, their mean.
    auto values = [&](const char* test, const char* key) {
        std::vector<double> v;
        for (const PaperSeedRun& run : runs) v.push_back(num(run.summaries[test], key));
        return v;
    };
    auto mean = [](const std::vector<double>& v) {
        double sum = 0.0;
        for (double x : v) sum += x;
        return sum / static_cast<double>(v.size());
    };
    auto name_of = [&](const PaperSeedRun& run, const char* test) {
        return many ? std::string(test) + ", " + run.label : std::string(test);
    };
    // The value columns' header: "crushlab" for one run; each seed and the mean for several.
    std::string value_head = "crushlab", value_rule = "---|";
    if (many) {
        value_head.clear();
        value_rule.clear();
        for (const PaperSeedRun& run : runs) {
            value_head += "crushlab, " + run.label + " | ";
            value_rule += "---|";
        }
        value_head += "mean";
        value_rule += "---|";
    }
    auto value_cells = [&](const std::vector<double>& v, double scale, const char* unit, const char* format = "%.4g") {
        auto cell = [&](double x) { return x != 0.0 ? fmt(format, x * scale) + (*unit ? std::string(" ") + unit : "") : std::string("—"); };
        std::string r;
        if (many)
            for (double x : v) r += cell(x) + " | ";
        return r + cell(mean(v));
    };

    const nlohmann::json& first = runs.front().summaries;
    const bool paper_material = !(first.contains("ucs") && first["ucs"].value("bonded_model", "flat_joint") == "parallel_bond");
    std::string r = paper_material ? "# crushlab: the paper's tests on its calibrated gypsum\n\n"
                                   : "# crushlab: the paper's tests on a parallel-bonded gypsum\n\n";
    r += "Reference: " + t["source"].get<std::string>() + ". Material: " +
         (paper_material ? std::string("the paper's Table 3 (E* 8 GPa, κ* 3, μ 0.577, σ_c 4 MPa, c 23 MPa, φ 30°), no tuning")
                         : std::string("parallel bonds (`--material`; the [parallel_bond] and [linear] tables of cases/*.toml), not the paper's flat joint")) +
         ". crushlab " CRUSHLAB_VERSION ".";
    if (many) {
        r += " Genesis seeds:";
        for (const PaperSeedRun& run : runs) r += " " + run.label.substr(run.label.find(' ') + 1) + (&run == &runs.back() ? "" : ",");
        r += "; each seed's specimens, runs and report in its own folder (`" + runs.front().prefix + "` …), figures "
             "below per seed and as the mean of the seeds.";
    }
    r += "\n\n";
    if (quick)
        r += "**QUICK RUN: small specimens (a few thousand balls, L/d well below the paper's 38.5). These numbers are a "
             "smoke test and are not comparable with the paper.**\n\n";
    r += "| run | balls | joints | L/d | steps | time step | wall time | ball-steps/s | threads | stop |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const PaperSeedRun& run : runs)
        for (const char* name : kTests) {
            const nlohmann::json& j = run.summaries[name];
            r += "| " + name_of(run, name) + " | " + std::to_string(j["balls"].get<std::size_t>()) + " | " +
                 std::to_string(j["joints"].get<std::size_t>()) + " | " + fmt("%.1f", j["specimen"]["l_over_d"].get<double>()) +
                 " | " + std::to_string(j["steps"].get<std::uint64_t>()) + " | " + fmt("%.3g s", num(j, "time_step_s")) + " | " +
                 format_duration(num(j, "wall_seconds")) + " | " + fmt("%.3g", num(j, "ball_steps_per_second")) + " | " +
                 std::to_string(j["threads"].get<int>()) + " | " + j["stop_reason"].get<std::string>() + " |\n";
        }
    // Where the time went (summary.json's profile; docs/manual.md): the two phases and the largest stages.
    r += "\nWhere the time went (each run's `profile`; `tools/profile_table.py` prints every stage):\n\n"
         "| run | to the peak | after the peak | joint kernels | gather | rest of the engine | runner (test, logs, snapshots, checkpoints) |\n"
         "|---|---|---|---|---|---|---|\n";
    for (const PaperSeedRun& run : runs)
        for (const char* name : kTests) {
            const nlohmann::json& j = run.summaries[name];
            if (!j.contains("profile")) continue;
            const nlohmann::json& p = j["profile"];
            const nlohmann::json& w = p["whole"]["seconds"];
            const double wall = p["whole"]["wall_s"].get<double>();
            double engine = 0.0;
            for (const char* k : {"neighbours", "time_step", "pack", "contact_forces", "joint_events", "walls", "integrate"})
                engine += w[k].get<double>();
            const double runner = w["test_control"].get<double>() + w["crack_log"].get<double>() + w["history"].get<double>() +
                                  w["snapshots"].get<double>() + w["checkpoints"].get<double>();
            auto phase = [&](const char* ph) {
                return format_duration(p[ph]["wall_s"].get<double>()) + " (" +
                       fmt("%.3g", p[ph]["ball_steps_per_second"].get<double>()) + " ball-steps/s)";
            };
            auto share = [&](double x) { return wall > 0 ? fmt("%.0f %%", 100.0 * x / wall) : std::string("—"); };
            r += "| " + name_of(run, name) + " | " + phase("to_peak") + " | " + phase("after_peak") + " | " +
                 share(w["joints"].get<double>()) + " | " + share(w["gather"].get<double>()) + " | " + share(engine) + " | " +
                 share(runner) + " |\n";
        }
    // A row against a reference: the runs' values and the deviation of their mean (per cent, or a difference).
    auto row = [&](const std::string& name, double reference, const std::vector<double>& v, double scale, const char* unit,
                   bool absolute = false) {
        const double m = mean(v);
        std::string dev;
        if (absolute) dev = fmt("%+.3f", m - reference);
        else if (reference != 0.0) dev = fmt("%+.1f %%", 100.0 * (m - reference) / reference);
        return "| " + name + " | " + fmt("%.4g", reference * scale) + (*unit ? std::string(" ") + unit : "") + " | " +
               value_cells(v, scale, unit) + " | " + dev + " |\n";
    };
    const std::string head = "| property | paper | " + value_head + " | deviation |\n|---|---|" + value_rule + "---|\n";
    r += "\n## Table 4: against the paper's numerical material (PFC3D)\n\n" + head;
    r += row("UCS", t4["ucs_pa"], values("ucs", "ucs_pa"), 1e-6, "MPa");
    r += row("Young's modulus E (secant at 50 %)", t4["young_modulus_pa"], values("ucs", "young_modulus_pa"), 1e-9, "GPa");
    r += row("Poisson's ratio ν (secant at 50 %, measurement spheres)", t4["poisson_ratio"], values("ucs", "poisson_ratio"), 1.0,
             "", true);
    r += row("tensile strength σ_t (Brazilian)", t4["tensile_strength_pa"], values("brazilian", "tensile_strength_pa"), 1e-6,
             "MPa");
    r += "\n## Table 1: against the laboratory gypsum\n\n" + head;
    r += row("UCS", t1["ucs_pa"], values("ucs", "ucs_pa"), 1e-6, "MPa");
    r += row("Young's modulus E", t1["young_modulus_pa"], values("ucs", "young_modulus_pa"), 1e-9, "GPa");
    r += row("Poisson's ratio ν", t1["poisson_ratio"], values("ucs", "poisson_ratio"), 1.0, "", true);
    r += row("tensile strength σ_t", t1["tensile_strength_pa"], values("brazilian", "tensile_strength_pa"), 1e-6, "MPa");
    // Secondary figures, one value per run joined by " / ".
    auto joined = [&](const char* test, const char* key, double scale, const char* format) {
        std::string out;
        for (const PaperSeedRun& run : runs)
            out += (out.empty() ? "" : " / ") + fmt(format, num(run.summaries[test], key) * scale);
        return out;
    };
    r += "\nE and ν are secant values at 50 % of the peak with both strains from the measurement spheres. Also "
         "measured" + std::string(many ? " (per seed)" : "") + ": from the platens' axial strain E " +
         joined("ucs", "young_modulus_platens_pa", 1e-9, "%.4g") + " GPa and ν " + joined("ucs", "poisson_ratio_platens", 1.0, "%.3f") +
         "; chords over 25–50 % of the peak: modulus " + joined("ucs", "young_modulus_tangent_pa", 1e-9, "%.4g") + " GPa, ν " +
         joined("ucs", "poisson_ratio_chord", 1.0, "%.3f") + "; ν from the lateral-surface balls " +
         joined("ucs", "poisson_ratio_surface", 1.0, "%.3f") + ", axial strain at peak " +
         joined("ucs", "axial_strain_at_peak", 1.0, "%.4g") + "; Brazilian cracks at the peak within D/6 of the loaded diameter: " +
         joined("brazilian", "central_band_share_at_peak", 100.0, "%.0f %%") + " of " + joined("brazilian", "cracks_at_peak", 1.0, "%.0f") +
         ".\n";

    r += "\n## Ball–plane test of the sphere\n\n| property | paper (PFC3D) | laboratory | " + value_head +
         " | deviation from the paper's model |\n|---|---|---|" + value_rule + "---|\n";
    auto bp_row = [&](const std::string& name, double numerical, double lab, const std::vector<double>& v, double scale,
                      const char* unit) {
        auto cell = [&](double x) { return x > 0 ? fmt("%.4g", x * scale) + " " + unit : std::string("—"); };
        const std::string dev = numerical > 0 ? fmt("%+.1f %%", 100.0 * (mean(v) - numerical) / numerical) : "—";
        r += "| " + name + " | " + cell(numerical) + " | " + cell(lab) + " | " + value_cells(v, scale, unit) + " | " + dev + " |\n";
    };
    bp_row("peak force", bpn["peak_force_n"], bpl["peak_force_n"], values("ball_plane", "peak_force_n"), 1e-3, "kN");
    bp_row("main-stage stiffness (30–80 % of peak)", bpn["stiffness_n_per_m"], bpl["stiffness_n_per_m"],
           values("ball_plane", "stiffness_n_per_m"), 1e-6, "kN/mm");
    bp_row("secant stiffness (peak force / displacement at peak)", 0, 0, values("ball_plane", "secant_stiffness_n_per_m"), 1e-6,
           "kN/mm");
    std::vector<double> hertz;
    for (const PaperSeedRun& run : runs) {
        const nlohmann::json& bp = run.summaries["ball_plane"];
        hertz.push_back(num(bp, "hertz_force_at_peak_displacement_n") / std::max(num(bp, "displacement_at_peak_m"), 1e-30));
    }
    if (mean(hertz) > 0.0)
        bp_row("Hertz sphere of the UCS's E and ν: secant to the same displacement", 0, 0, hertz, 1e-6, "kN/mm");
    bp_row("initial-stage stiffness (< 30 % of peak)", 0, bpl["initial_stiffness_n_per_m"],
           values("ball_plane", "initial_stiffness_n_per_m"), 1e-6, "kN/mm");
    bp_row("displacement at peak", 0, 0, values("ball_plane", "displacement_at_peak_m"), 1e3, "mm");
    bp_row("force at the first element break", 0, 0, values("ball_plane", "first_crack_force_n"), 1e-3, "kN");
    bp_row("force at 1 % of the cracks at peak", 0, 0, values("ball_plane", "crack_onset_1pct_force_n"), 1e-3, "kN");
    bp_row("force at 10 % of the cracks at peak", 0, 0, values("ball_plane", "crack_onset_10pct_force_n"), 1e-3, "kN");
    const double peak = mean(values("ball_plane", "peak_force_n"));
    r += "\nThe laboratory saw the first visible cracks at about " +
         fmt("%.0f %%", 100.0 * bpl["first_visible_crack_fraction_of_peak"].get<double>()) +
         " of the peak; the count reaches 10 % of its value at the peak at " +
         fmt("%.0f %%", peak > 0 ? 100.0 * mean(values("ball_plane", "crack_onset_10pct_force_n")) / peak : 0.0) +
         " of our peak (an indication only: a single element break is far below what an eye sees).\n";
    for (const PaperSeedRun& run : runs) {
        const nlohmann::json& bp = run.summaries["ball_plane"];
        const std::string who = many ? "\n**" + run.label + ".** " : "\n";
        const double tension = bp["cracks"]["tension"].get<double>(), shear = bp["cracks"]["shear"].get<double>();
        r += who + "Cracks at the end: " + fmt("%.0f", tension) + " tension, " + fmt("%.0f", shear) + " shear (" +
             fmt("%.1f %%", tension + shear > 0 ? 100.0 * tension / (tension + shear) : 0.0) +
             " in tension; the paper: most broken bonds failed in tension).\n";
        if (bp.contains("fragments")) {
            const nlohmann::json& f = bp["fragments"];
            r += "\nFragments at the end: " + std::to_string(f["count"].get<std::size_t>()) + " with at least " +
                 fmt("%.0f %%", 100.0 * f["threshold_mass_fraction"].get<double>()) + " of the mass (largest " +
                 fmt("%.1f %%", 100.0 * f["largest_mass_fraction"].get<double>()) + ", second " +
                 fmt("%.1f %%", 100.0 * f["second_mass_fraction"].get<double>()) +
                 "; the paper: the sphere splits into two main pieces).\n";
        }
        auto cone_line = [&](const char* key, const char* rule) {
            if (!bp.contains(key)) return;
            const nlohmann::json& cc = bp[key];
            if (cc.value("found", false))
                r += std::string("\nCone core just after failure, ") + rule + ": " + std::to_string(cc["balls"].get<std::size_t>()) +
                     " balls, " + fmt("%.1f mm", 1e3 * cc["diameter_m"].get<double>()) + " across and " +
                     fmt("%.1f mm", 1e3 * cc["depth_m"].get<double>()) + " deep, apex " +
                     fmt("%.0f°", cc["apex_angle_deg"].get<double>()) + ", " +
                     fmt("%.0f %%", 100.0 * cc["boundary_shear_share"].get<double>()) +
                     " of its boundary cracks in shear (the experiment on the 50 mm sphere: about 11 mm across and 12 mm deep).\n";
            else
                r += std::string("\nNo cone core found just after failure by the ") + rule + ": " + cc.value("note", std::string()) +
                     ".\n";
        };
        cone_line("cone_core", "kinematic rule (docs/lab-tests.md)");
        cone_line("bonded_cone", "bonded rule (the paper's description, docs/lab-tests.md)");
    }
    r += "\n### Load stages\n\n| " + std::string(many ? "seed | " : "") +
         "stage | force | reached | displacement | tension cracks | shear cracks |\n|" + (many ? "---|" : "") +
         "---|---|---|---|---|---|\n";
    for (const PaperSeedRun& run : runs) {
        const nlohmann::json& bp = run.summaries["ball_plane"];
        if (!bp.contains("stages")) continue;
        for (const nlohmann::json& st : bp["stages"])
            r += "| " + (many ? run.label + " | " : std::string()) + st["label"].get<std::string>() + " | " +
                 fmt("%.4g kN", st["force_n"].get<double>() * 1e-3) + " | " + (st["reached"].get<bool>() ? "yes" : "not reached") +
                 " | " + fmt("%.4g mm", st["displacement_m"].get<double>() * 1e3) + " | " +
                 std::to_string(st["cracks"]["tension"].get<std::size_t>()) + " | " +
                 std::to_string(st["cracks"]["shear"].get<std::size_t>()) + " |\n";
    }
    r += "\n## Quasi-static checks\n\n| run | closing speed | max |F_top − F_bottom| / F_peak up to the peak |\n|---|---|---|\n";
    for (const PaperSeedRun& run : runs)
        for (const char* name : kTests)
            r += "| " + name_of(run, name) + " | " + fmt("%.4g m/s", num(run.summaries[name], "closing_speed_m_per_s")) + " | " +
                 fmt("%.2f %%", 100.0 * num(run.summaries[name], "force_imbalance_to_peak")) + " |\n";
    r += "\nThe ball–plane test has a fixed bottom plate, so its imbalance includes the wave transit by design; the "
         "speed checks are in docs/validation.md.\n";
    if (plots) {
        r += "\n## Plots\n";
        for (const PaperSeedRun& run : runs)
            for (const char* name : kTests) {
                const std::string dir = run.prefix + name, title = name_of(run, name);
                r += "\n### " + title + "\n\n![" + title + ": load curve](" + dir + "/plots/curve.png)\n![" + title +
                     ": cracks](" + dir + "/plots/cracks.png)\n![" + title + ": cross-sections with the cracks by load stage](" +
                     dir + "/plots/sections.png)\n" +
                     (std::string(name) == "ball_plane"
                          ? "![" + title + ": velocity just after failure, with the cone core](" + dir + "/plots/velocity.png)\n![" +
                                title + ": whole joints per ball under the plate](" + dir + "/plots/intact_bonds.png)\n"
                          : std::string());
            }
    }
    r += "\nRun directories: " + (many ? "per seed (`" + runs.front().prefix + "` …), " : std::string()) +
         "`ucs/`, `brazilian/`, `ball_plane/` (summary.json, history.csv, cracks.csv, vtk/); the cases that ran: `cases/`.\n";
    return r;
}

std::string paper_report(const nlohmann::json& summaries, const nlohmann::json& targets, bool quick, bool plots) {
    return paper_report(std::vector<PaperSeedRun>{{"", "", summaries}}, targets, quick, plots);
}

namespace {

/// A paper test's case for one seed; the ball–plane test's Hertz curve takes the material's E and ν as the
/// seed's UCS run measured them (summaries: those of the seed's runs so far).
std::string seed_case_text(const std::string& test, const PaperOptions& o, std::uint64_t seed, const nlohmann::json& summaries) {
    std::string text = paper_case_text(test, o.quick, seed);
    if (test == "ball_plane" && summaries.contains("ucs") && num(summaries["ucs"], "young_modulus_pa") > 0.0) {
        text = replace_line(text, "hertz_young_modulus_pa", fmt("%.6g", num(summaries["ucs"], "young_modulus_pa")));
        text = replace_line(text, "hertz_poisson_ratio", fmt("%.4f", num(summaries["ucs"], "poisson_ratio")));
    }
    if (!o.material_file.empty())
        text = case_with_material(text, "examples/gypsum/" + test + ".toml", read_file(o.material_file), o.material_file);
    return text;
}

/// The three tests of one genesis seed through Slurm (docs/calibration.md, "Running on a cluster"): the UCS
/// and the Brazilian test as array tasks, then the ball–plane test, whose Hertz curve needs the UCS's E and
/// ν. Each task writes its run directory, log, status and plots; the collector reads the summaries.
nlohmann::json run_paper_seed_on_slurm(const std::filesystem::path& dir, std::uint64_t seed, const PaperOptions& o) {
    namespace fs = std::filesystem;
    nlohmann::json summaries;
    const auto summary_of = [&](const std::string& test) {
        try {
            const nlohmann::json j = nlohmann::json::parse(read_file((dir / test / "summary.json").string()));
            if (j.value("status", "") == "complete") return j;
        } catch (const std::exception&) {
        }
        return nlohmann::json();
    };
    const auto run = [&](const std::vector<std::string>& tests) {
        std::vector<SlurmItem> items;
        for (const std::string& test : tests) {
            const std::string text = seed_case_text(test, o, seed, summaries);
            const std::string case_path = (dir / "cases" / (test + ".toml")).string();
            write_file_atomic(case_path, text);
            const LabCase c = parse_lab_case(text, case_path);
            if (o.existing == ExistingRun::Replace) fs::remove_all(dir / test);
            else if (!summary_of(test).is_null()) continue;  // complete: taken as it is
            const double balls = c.genesis ? estimated_ball_count(c.genesis->vessel, c.genesis->ball_diameter_min_m,
                                                                  c.genesis->ball_diameter_max_m)
                                           : 0.0;
            items.push_back({test, test, text, false, balls, false});
        }
        if (o.progress && !items.empty())
            std::fprintf(stderr, "== crushlab paper%s: %zu test(s) through Slurm ==\n", o.quick ? " (quick)" : "", items.size());
        run_on_slurm(items, dir.string(), o.cache_dir, o.executor, o.progress, [&](std::size_t i, const SlurmEnd& e) {
            if (o.progress)
                std::fprintf(stderr, "crushlab paper: %s ended with exit status %d%s%s\n", items[i].name.c_str(), e.code,
                             e.cause.empty() ? "" : ": ", e.cause.c_str());
        });
        for (const std::string& test : tests) {
            summaries[test] = summary_of(test);
            if (summaries[test].is_null())
                throw std::runtime_error("the " + test + " run did not complete through Slurm: see " + (dir / (test + ".log")).string() +
                                         " and " + (dir / "slurm" / "logs").string() + "; --resume submits it again");
        }
    };
    run({"ucs", "brazilian"});
    run({"ball_plane"});
    return summaries;
}

/// The three tests of one genesis seed into dir (cases/, ucs/, brazilian/, ball_plane/, report.md).
PaperSeedRun run_paper_seed(const std::filesystem::path& dir, std::uint64_t seed, const PaperOptions& o,
                            const nlohmann::json& targets, bool& plots) {
    namespace fs = std::filesystem;
    fs::create_directories(dir / "cases");
    nlohmann::json summaries;
    if (o.executor.kind == "slurm") {
        summaries = run_paper_seed_on_slurm(dir, seed, o);
        // The tasks drew their runs' plots (when matplotlib is there).
        plots = true;
        for (const char* test : kTests) plots = plots && fs::exists(dir / test / "plots" / "curve.png");
        write_file_atomic((dir / "report.md").string(), paper_report(summaries, targets, o.quick, plots));
        return {"seed " + std::to_string(seed), "seed-" + std::to_string(seed) + "/", summaries};
    }
    for (const char* test : kTests) {
        const std::string text = seed_case_text(test, o, seed, summaries);
        const std::string case_path = (dir / "cases" / (std::string(test) + ".toml")).string();
        write_file_atomic(case_path, text);
        LabCase c = parse_lab_case(text, case_path);
        c.plots = false;  // drawn for all three at the end
        LabRunOptions lo;
        lo.out_dir = (dir / test).string();
        lo.threads = o.threads;
        lo.progress = o.progress;
        lo.cache_dir = o.cache_dir;
        lo.existing = o.existing;
        if (o.progress)
            std::fprintf(stderr, "== crushlab paper: %s%s%s ==\n", test, o.quick ? " (quick)" : "",
                         o.seeds.size() > 1 ? (", seed " + std::to_string(seed)).c_str() : "");
        summaries[test] = run_lab(c, lo);
    }
    // Plots by tools/plot_lab.py (matplotlib under /usr/bin/python3) when the source tree and it are there. A
    // sub-run kept from a published report (its summary and plots only, as docs/paper/ holds them) keeps its plots.
    std::vector<std::string> runs;
    bool kept_plots = true;
    for (const char* test : kTests) {
        if (fs::exists(dir / test / "history.csv")) runs.push_back((dir / test).string());
        else kept_plots = kept_plots && fs::exists(dir / test / "plots" / "curve.png");
    }
    plots = kept_plots && (runs.empty() || plot_lab_runs(runs, o.progress));
    if (!plots && o.progress) std::fprintf(stderr, "crushlab paper: no plots (tools/plot_lab.py or matplotlib missing)\n");
    write_file_atomic((dir / "report.md").string(), paper_report(summaries, targets, o.quick, plots));
    return {"seed " + std::to_string(seed), "seed-" + std::to_string(seed) + "/", summaries};
}

}  // namespace

void paper_command(const PaperOptions& o) {
    namespace fs = std::filesystem;
    const fs::path dir(o.out_dir);
    if (!o.material_file.empty()) load_material_file(o.material_file);  // its errors name it, before any work
    if (o.existing == ExistingRun::Refuse && fs::exists(dir) && !fs::is_empty(dir))
        throw InputError(o.out_dir, 0, "--out",
                         "exists and is not empty: give --force to replace it, --resume to continue it, or another directory");
    for (std::size_t i = 0; i < o.seeds.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (o.seeds[i] == o.seeds[j])
                throw InputError("", 0, "--seed", "seed " + std::to_string(o.seeds[i]) + " is given twice: give each seed once");
    const auto start = std::chrono::steady_clock::now();
    const nlohmann::json targets = nlohmann::json::parse(embedded_file("data/reference/targets.json"));
    bool plots = false;
    if (o.seeds.size() <= 1) {
        run_paper_seed(dir, o.seeds.empty() ? 0 : o.seeds.front(), o, targets, plots);
    } else {
        // Several seeds: each into seed-N/ as a one-seed run would be, then one report over all of them.
        std::vector<PaperSeedRun> runs;
        bool all_plots = true;
        for (std::uint64_t seed : o.seeds) {
            runs.push_back(run_paper_seed(dir / ("seed-" + std::to_string(seed)), seed, o, targets, plots));
            all_plots = all_plots && plots;
        }
        write_file_atomic((dir / "report.md").string(), paper_report(runs, targets, o.quick, all_plots));
    }
    if (o.progress) {
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(stderr, "crushlab paper: wrote %s in %s\n", (dir / "report.md").string().c_str(), format_duration(t).c_str());
    }
}

}  // namespace crushlab
