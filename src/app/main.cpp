/// \file The crushlab command line: parse, call, report. Exit status: 0 success, 1 failure while running,
/// 2 bad input (nothing written).
#include <csignal>
#include <cstdio>
#include <cmath>
#include <cstdlib>

#include <unistd.h>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "session/run_analysis.hpp"
#include "session/bench.hpp"
#include "session/calibrate.hpp"
#include "session/genesis_command.hpp"
#include "session/paper.hpp"
#include "session/run_case.hpp"
#include "session/run_lab.hpp"
#include "session/slurm_executor.hpp"
#include "core/error.hpp"
#include "io/case_file.hpp"
#include "io/lab_case.hpp"
#include "io/run_directory.hpp"

namespace {

/// "1500" (MB), or a number with K, M, G or T: megabytes, for --task-memory.
std::string megabytes(std::string& v) {
    std::size_t used = 0;
    double x = 0;
    try {
        x = std::stod(v, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    const std::string unit = used ? v.substr(used) : "";
    const double scale = unit.empty() || unit == "M" || unit == "m" ? 1.0 : unit == "K" || unit == "k" ? 1.0 / 1024
                         : unit == "G" || unit == "g" ? 1024.0 : unit == "T" || unit == "t" ? 1024.0 * 1024 : -1.0;
    if (!used || scale < 0 || !(x * scale >= 1) || x * scale > 1e9)
        return v + " is not a memory size: give megabytes (1500) or a number with K, M, G or T (2G), at least 1 MB";
    v = std::to_string(static_cast<long long>(std::ceil(x * scale)));
    return "";
}

/// Minutes, "H:MM:SS" or "D-HH:MM:SS" (Slurm's forms): minutes, for --task-time.
std::string minutes(std::string& v) {
    long long d = 0, h = 0, m = 0, sec = 0;
    char tail = 0;
    bool ok = false;
    if (std::sscanf(v.c_str(), "%lld-%lld:%lld:%lld%c", &d, &h, &m, &sec, &tail) == 4) ok = true;
    else if (d = 0; std::sscanf(v.c_str(), "%lld:%lld:%lld%c", &h, &m, &sec, &tail) == 3) ok = true;
    else if (h = 0, sec = 0; std::sscanf(v.c_str(), "%lld%c", &m, &tail) == 1) ok = true;
    const long long total = d * 1440 + h * 60 + m + (sec > 0 ? 1 : 0);
    if (!ok || d < 0 || h < 0 || m < 0 || sec < 0 || sec > 59 || ((d > 0 || h > 0 || sec > 0) && (m > 59 || (d > 0 && h > 23))) ||
        total < 1 || total > 525600)
        return v + " is not a time limit: give minutes (90), H:MM:SS (1:30:00) or D-HH:MM:SS (2-00:00:00), between 1 minute and a year";
    v = std::to_string(total);
    return "";
}

/// --executor and the Slurm options of calibrate, fit and paper.
void add_executor_options(CLI::App* app, crushlab::ExecutorOptions& e) {
    app->add_option("--executor", e.kind,
                    "Where the runs go: local (child processes here, the default) or slurm (a genesis job, then job arrays)")
        ->check(CLI::IsMember({"local", "slurm"}));
    app->add_option("--partition", e.partition, "--executor slurm: the partition (sbatch --partition; default: the cluster's)");
    app->add_option("--account", e.account, "--executor slurm: the account (sbatch --account)");
    app->add_option("--task-threads", e.task_threads, "--executor slurm: threads of each task (default: one per 50,000 balls, up to 8)")
        ->check(CLI::Range(1, 1024));
    app->add_option("--task-memory", e.task_memory_mb,
                    "--executor slurm: memory limit of each task, MB or with K/M/G/T (default: 256 MB + 12 kB a ball)")
        ->transform(CLI::Validator(megabytes, "SIZE"));
    app->add_option("--task-time", e.task_time_minutes,
                    "--executor slurm: time limit of each task, minutes, H:MM:SS or D-HH:MM:SS (default: from the run's size)")
        ->transform(CLI::Validator(minutes, "TIME"));
    app->add_option("--poll", e.poll_seconds, "--executor slurm: seconds between two squeue calls (default 30)")->check(CLI::Range(1, 3600));
}

/// The Slurm options are refused without --executor slurm.
void check_executor_options(const CLI::App* app, const crushlab::ExecutorOptions& e) {
    if (e.kind == "slurm") return;
    for (const char* name : {"--partition", "--account", "--task-threads", "--task-memory", "--task-time", "--poll"})
        if (app->count(name))
            throw crushlab::InputError("", 0, name, "is an option of --executor slurm: give --executor slurm, or leave it out");
}

}  // namespace

int main(int argc, char** argv) {
    using namespace crushlab;
    // Genesis alternates short parallel loops with serial measures; there idle OpenMP threads should
    // sleep rather than spin (1:55 instead of 2:08 for the 50 mm sphere; the plain step is 8 % faster
    // spinning, so only genesis does this — docs/performance.md). libgomp reads the policy when it
    // loads, so the process re-executes itself once with it set; a user's own setting is left alone.
    if (argc > 1 && std::string(argv[1]) == "genesis" && !std::getenv("OMP_WAIT_POLICY")) {
        ::setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
        ::execv("/proc/self/exe", argv);  // returns only if it failed: carry on with the default policy
    }
    CLI::App app{"crushlab — discrete element modelling of rock-like breakage with bonded balls", "crushlab"};
    app.set_version_flag("--version", std::string("crushlab ") + CRUSHLAB_VERSION);
    app.require_subcommand(1);

    std::string case_path;
    RunOptions run_options;
    bool quiet = false;
    CLI::App* run = app.add_subcommand("run", "Run a case file and write its run directory");
    run->add_option("case", case_path, "Case file (TOML)")->required();
    run->add_option("--out", run_options.out_dir, "Run directory to write (created if needed)")->required();
    run->add_option("--threads", run_options.threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
    run->add_flag("--quiet", quiet, "No progress lines");
    bool force = false, resume = false;
    std::string cache_dir;
    CLI::Option* force_option = run->add_flag("--force", force, "Replace the run directory if it exists");
    run->add_flag("--resume", resume, "Continue the run directory (a complete run is left as it is)")->excludes(force_option);
    run->add_option("--cache", cache_dir, "Specimen cache folder (default $CRUSHLAB_CACHE or ~/.cache/crushlab)");
    run->add_option("--stop-at-step", run_options.stop_at_step,
                    "Checkpoint and stop once this step is done (exit 0); --resume continues, bit for bit")
        ->check(CLI::PositiveNumber);

    PaperOptions paper_options;
    bool paper_force = false, paper_resume = false;
    CLI::App* paper = app.add_subcommand("paper", "Run the paper's UCS, Brazilian and ball-plane tests and write report.md");
    paper->add_option("--out", paper_options.out_dir, "Output directory")->required();
    paper->add_flag("--quick", paper_options.quick, "Small specimens (about 3 minutes; not comparable with the paper)");
    paper->add_option("--seed", paper_options.seeds,
                      "Genesis seed of the three specimens (default: the cases' own, 1); repeat it for several seeds, "
                      "each into OUT/seed-N/ with one report.md over all")
        ->check(CLI::PositiveNumber);
    paper->add_option("--threads", paper_options.threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
    CLI::Option* paper_force_option = paper->add_flag("--force", paper_force, "Replace existing sub-runs");
    paper->add_flag("--resume", paper_resume, "Skip every sub-run whose summary says complete")->excludes(paper_force_option);
    paper->add_option("--cache", paper_options.cache_dir, "Specimen cache folder");
    paper->add_option("--material", paper_options.material_file,
                      "Material file ([flat_joint], or [parallel_bond] with [linear]) in place of the paper's Table 3");
    paper->add_flag("--quiet", quiet, "No progress lines");
    add_executor_options(paper, paper_options.executor);

    BenchOptions bench_options;
    CLI::App* bench = app.add_subcommand("bench", "Measure step throughput on a dense random packing (JSON on stdout)");
    bench->add_option("--model", bench_options.model, "Contact model")->check(CLI::IsMember({"linear", "flat_joint"}));
    bench->add_option("--specimen", bench_options.specimen, "flat_joint: bond-and-load this specimen file (.clb)")
        ->check(CLI::ExistingFile);
    bench->add_option("--packing", bench_options.packing, "Step these balls ('x y z r' lines, metres) instead of a packing")
        ->check(CLI::ExistingFile);
    bench->add_option("--gap", bench_options.installation_gap_m, "flat_joint: installation gap g_i [m] (default 0.2 mm)")
        ->check(CLI::NonNegativeNumber);
    bench->add_option("--balls", bench_options.balls, "Number of balls")->check(CLI::Range(2, 10'000'000));
    bench->add_option("--steps", bench_options.steps, "Timed steps")->check(CLI::Range(1, 100'000'000));
    bench->add_option("--threads", bench_options.threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
    bench->add_option("--seed", bench_options.seed, "Packing seed");
    bench->add_option("--tile", bench_options.tile, "Repeat the packing (--balls) tile × tile × tile times side by side")
        ->check(CLI::Range(1, 20));
    bench->add_option("--frozen-shell", bench_options.frozen_shell_m,
                      "linear with --packing: freeze the balls within this distance [m] of the packing's bounding "
                      "cylinder and leave out the walls (the LAMMPS reference deck's set-up; 2.4e-3 there)")
        ->check(CLI::NonNegativeNumber);
    bench->add_option("--write-packing", bench_options.write_packing,
                      "Also write the balls benchmarked as 'x y z r' lines [m] to this file (to step them again with "
                      "--packing, or in another code)");
    bench->add_option("--lab", bench_options.lab_case,
                      "Time a window of this lab-test case's run (its walls, breakage and deletions) instead of a packing")
        ->check(CLI::ExistingFile);
    bench->add_option("--warmup-steps", bench_options.warmup_steps, "--lab: the run's steps before the timed window (untimed)");
    bench->add_option("--from-run", bench_options.from_run,
                      "--lab: start from the checkpoint of this run directory of the same case (a `crushlab run` "
                      "interrupted or still running); --warmup-steps then count from there")
        ->check(CLI::ExistingDirectory);
    bench->add_option("--cache", bench_options.cache_dir, "--lab: specimen cache folder");
    bench->add_option("--kernel-isa", bench_options.kernel_isa,
                      "Instruction set of the intact-joint kernel (default: the widest this CPU has)")
        ->check(CLI::IsMember({"base", "v3", "v4"}));

    GenesisOptions genesis_options;
    std::uint64_t genesis_seed = 0;
    CLI::App* genesis = app.add_subcommand("genesis", "Build a bonded specimen from a genesis case and write FILE.clb");
    genesis->add_option("case", genesis_options.case_path, "Genesis case file (TOML)")->required();
    genesis->add_option("--out", genesis_options.out_path, "Specimen file to write (.clb)")->required();
    CLI::Option* seed_option = genesis->add_option("--seed", genesis_seed, "Override the case's seed");
    genesis->add_option("--threads", genesis_options.threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
    genesis->add_option("--cache", genesis_options.cache_dir,
                        "Take the specimen from this specimen cache when it is there, and store it there when built");
    genesis->add_option("--checkpoint-every", genesis_options.checkpoint_every_s,
                        "Wall time between genesis checkpoints [s] (default 300; 0: only when stopped)")
        ->check(CLI::NonNegativeNumber);
    genesis->add_option("--stop-at-step", genesis_options.stop_at_step,
                        "Stop the packing at its first boundary (every 100 steps) at or after this step, checkpointed; "
                        "the same command without it continues");

    std::string info_path;
    bool info_json = false;
    CLI::App* info = app.add_subcommand("info", "Verify a specimen file and print its summary");
    info->add_option("file", info_path, "Specimen file (.clb)")->required();
    info->add_flag("--json", info_json, "The report as JSON on stdout");

    CalibrateOptions calibrate_options;
    bool calibrate_force = false, calibrate_resume = false;
    CLI::App* calibrate = app.add_subcommand("calibrate", "Run an orthogonal design of UCS and Brazilian tests, then its ANOVA");
    calibrate->add_option("file", calibrate_options.file, "Calibration file (TOML)")->required();
    calibrate->add_option("--out", calibrate_options.out_dir, "Output folder (runs.csv, anova, plots, the runs)")->required();
    calibrate->add_option("--jobs", calibrate_options.jobs, "Parallel runs (default: one per core)")->check(CLI::NonNegativeNumber);
    CLI::Option* calibrate_force_option = calibrate->add_flag("--force", calibrate_force, "Replace the output folder");
    calibrate->add_flag("--resume", calibrate_resume, "Continue: finished runs are kept, interrupted ones resume")
        ->excludes(calibrate_force_option);
    calibrate->add_flag("--retry-failed", calibrate_options.retry_failed, "With --resume: run the failed runs again");
    calibrate->add_option("--cache", calibrate_options.cache_dir, "Specimen cache folder");
    calibrate->add_flag("--quiet", quiet, "No progress lines");
    add_executor_options(calibrate, calibrate_options.executor);

    std::string anova_runs, anova_out;
    double anova_alpha = 0.05;
    CLI::App* anova = app.add_subcommand("anova", "The multifactor ANOVA of a table of runs (runs.csv)");
    anova->add_option("runs", anova_runs, "Table of runs (CSV: run, seed, status, <key>, <key>_level, responses)")->required();
    anova->add_option("--out", anova_out, "Output folder")->required();
    anova->add_option("--alpha", anova_alpha, "Significance level (default 0.05)")->check(CLI::Range(1e-9, 0.5));
    anova->add_flag("--quiet", quiet, "No progress lines");

    FitOptions fit_options;
    bool fit_force = false, fit_resume = false;
    CLI::App* fit = app.add_subcommand("fit", "Fit the micro-parameters of a calibration file to its targets");
    fit->add_option("file", fit_options.file, "Calibration file (TOML): factors (what to fit), targets, [fit]")->required();
    fit->add_option("--out", fit_options.out_dir, "Output folder (fit.csv, fit.json, the runs)")->required();
    fit->add_option("--design", fit_options.design_dir, "A calibrate output folder to start from (its runs.csv)")->check(CLI::ExistingDirectory);
    fit->add_option("--jobs", fit_options.jobs, "Parallel runs (default: one per core)")->check(CLI::NonNegativeNumber);
    CLI::Option* fit_force_option = fit->add_flag("--force", fit_force, "Replace the output folder");
    fit->add_flag("--resume", fit_resume, "Continue: finished runs are replayed from their summaries")->excludes(fit_force_option);
    fit->add_option("--cache", fit_options.cache_dir, "Specimen cache folder");
    fit->add_flag("--quiet", quiet, "No progress lines");
    add_executor_options(fit, fit_options.executor);

    std::string analyze_dir;
    CLI::App* analyze = app.add_subcommand("analyze", "Recompute the breakage analysis and plots of a finished lab-test run");
    analyze->add_option("run", analyze_dir, "Run directory")->required()->check(CLI::ExistingDirectory);
    analyze->add_flag("--quiet", quiet, "No progress lines");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }

    try {
        const auto policy = [](bool f, bool r) {
            return f ? ExistingRun::Replace : r ? ExistingRun::Resume : ExistingRun::Refuse;
        };
        if (*run) {
            const std::string text = read_file(case_path);
            try {
                if (is_lab_case_text(text)) {
                    LabRunOptions o;
                    o.out_dir = run_options.out_dir;
                    o.threads = run_options.threads;
                    o.progress = !quiet;
                    o.cache_dir = cache_dir;
                    o.existing = policy(force, resume);
                    o.stop_at_step = run_options.stop_at_step;
                    run_lab(parse_lab_case(text, case_path), o);
                } else {
                    run_options.progress = !quiet;
                    run_options.existing = policy(force, resume);
                    run_case(parse_case(text, case_path), run_options);
                }
            } catch (const RunInterrupted& e) {
                if (e.signal == 0) {  // --stop-at-step
                    std::fprintf(stderr, "\ncrushlab: %s (--stop-at-step); checkpoint written. Continue with:\n"
                                         "  crushlab run %s --out %s --resume\n", e.what(), case_path.c_str(), run_options.out_dir.c_str());
                    return 0;
                }
                std::fprintf(stderr, "\ncrushlab: %s by %s; %s. Resume with:\n  crushlab run %s --out %s --resume\n",
                             e.what(), e.signal == SIGINT ? "SIGINT" : "SIGTERM", e.kept.c_str(), case_path.c_str(), run_options.out_dir.c_str());
                return 128 + e.signal;
            } catch (const PhysicsFailure& e) {
                std::fprintf(stderr, "\ncrushlab: the run was stopped: %s\n  (summary.json says \"failed\"; history.csv and "
                                     "cracks.csv hold the run up to here)\n", e.what());
                return 3;
            }
        } else if (*calibrate || *fit) {
            check_executor_options(*calibrate ? calibrate : fit, *calibrate ? calibrate_options.executor : fit_options.executor);
            try {
                if (*calibrate) {
                    calibrate_options.progress = !quiet;
                    calibrate_options.existing = policy(calibrate_force, calibrate_resume);
                    return calibrate_command(calibrate_options) == 0 ? 0 : 1;
                }
                fit_options.progress = !quiet;
                fit_options.existing = policy(fit_force, fit_resume);
                return fit_command(fit_options);
            } catch (const RunInterrupted& e) {
                const std::string& file = *calibrate ? calibrate_options.file : fit_options.file;
                const std::string& out = *calibrate ? calibrate_options.out_dir : fit_options.out_dir;
                std::fprintf(stderr, "\ncrushlab: interrupted by %s; finished runs are kept and running ones checkpointed. "
                                     "Resume with:\n  crushlab %s %s --out %s --resume\n",
                             e.signal == SIGINT ? "SIGINT" : "SIGTERM", *calibrate ? "calibrate" : "fit", file.c_str(), out.c_str());
                return 128 + e.signal;
            }
        } else if (*analyze) {
            analyze_command(analyze_dir, !quiet);
        } else if (*anova) {
            anova_command(anova_runs, anova_out, anova_alpha, !quiet);
        } else if (*paper) {
            check_executor_options(paper, paper_options.executor);
            if (paper_options.executor.kind == "slurm") check_slurm(paper_options.executor);
            paper_options.progress = !quiet;
            paper_options.existing = policy(paper_force, paper_resume);
            try {
                paper_command(paper_options);
            } catch (const RunInterrupted& e) {
                std::fprintf(stderr, "\ncrushlab: paper interrupted by %s; finished runs are kept and running ones checkpointed. "
                                     "Resume with --resume and the same options\n", e.signal == SIGINT ? "SIGINT" : "SIGTERM");
                return 128 + e.signal;
            }
        } else if (*genesis) {
            if (*seed_option) genesis_options.seed = genesis_seed;
            return genesis_command(genesis_options);
        } else if (*info) {
            info_command(info_path, info_json);
        } else if (*bench) {
            if (!bench_options.specimen.empty() && bench_options.model != "flat_joint")
                throw InputError("", 0, "", "--specimen needs --model flat_joint (a specimen is bonded)");
            if (bench_options.frozen_shell_m > 0.0 && (bench_options.model != "linear" || bench_options.packing.empty()))
                throw InputError("", 0, "", "--frozen-shell needs --model linear and --packing (it freezes a packing's shell)");
            if (!bench_options.specimen.empty() && !bench_options.packing.empty())
                throw InputError("", 0, "", "--specimen and --packing: give one of them");
            if (!bench_options.lab_case.empty() && (!bench_options.specimen.empty() || !bench_options.packing.empty()))
                throw InputError("", 0, "", "--lab, --specimen and --packing: give one of them");
            if (bench_options.warmup_steps > 0 && bench_options.lab_case.empty())
                throw InputError("", 0, "", "--warmup-steps needs --lab (only a lab window has warm-up steps)");
            if (!bench_options.from_run.empty() && bench_options.lab_case.empty())
                throw InputError("", 0, "", "--from-run needs --lab and the case file that run ran");
            if (bench_options.specimen.empty() && bench_options.packing.empty() && bench_options.lab_case.empty())
                std::fprintf(stderr, "crushlab bench: building a packing of %zu balls (not timed)...\n", bench_options.balls);
            std::cout << run_bench(bench_options).dump(2) << std::endl;
        }
    } catch (const InputError& e) {
        std::fprintf(stderr, "crushlab: error: %s\n", e.what());
        return 2;
    } catch (const RunInterrupted& e) {  // a command without resumption of its own (bench --lab in its genesis)
        std::fprintf(stderr, "\ncrushlab: %s by %s; %s\n", e.what(), e.signal == SIGINT ? "SIGINT" : "SIGTERM", e.kept.c_str());
        return 128 + e.signal;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "crushlab: failed: %s\n", e.what());
        return 1;
    }
    return 0;
}
