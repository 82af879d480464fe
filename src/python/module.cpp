/// \file The Python module crushlab._crushlab (docs/python.md): cases, runs, specimens, lab tests and the
/// calibration tools, each a call into the library the command line uses. The Simulation class is in
/// simulation_binding.cpp. Bad input raises crushlab.CaseError (file, line, key); the run loops' SIGINT
/// becomes KeyboardInterrupt; a physics guard, crushlab.PhysicsError.
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <nlohmann/json.hpp>

#include "session/calibrate.hpp"
#include "session/genesis_command.hpp"
#include "session/paper.hpp"
#include "session/run_case.hpp"
#include "session/run_lab.hpp"
#include "calibration/design.hpp"
#include "calibration/runs_anova.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "io/calibration_files.hpp"
#include "io/genesis_case.hpp"
#include "io/run_directory.hpp"
#include "io/specimen_file.hpp"
#include "io/toml_reader.hpp"
#include "python/bindings.hpp"

namespace crushlab::python {

py::object to_python(const std::string& json_text) { return py::module_::import("json").attr("loads")(json_text); }

std::shared_ptr<Case> case_from_text(const std::string& text, const std::string& path) {
    auto c = std::make_shared<Case>();
    c->path = path;
    c->text = text;
    if (is_lab_case_text(text)) c->lab = parse_lab_case(text, path);
    else c->plain = parse_case(text, path);
    return c;
}

int checked_threads(int n) {
    if (n < 0) throw InputError("", 0, "threads", std::to_string(n) + " is not allowed: give 0 (all cores) or more");
    return n;
}

namespace {

PyObject* case_error = nullptr;     // crushlab.CaseError(ValueError)
PyObject* physics_error = nullptr;  // crushlab.PhysicsError(RuntimeError)

/// "refuse", "replace" or "resume", as --force and --resume choose on the command line.
ExistingRun existing_policy(const std::string& existing) {
    if (existing == "refuse") return ExistingRun::Refuse;
    if (existing == "replace") return ExistingRun::Replace;
    if (existing == "resume") return ExistingRun::Resume;
    throw InputError("", 0, "existing", "\"" + existing + "\" is not allowed: give \"refuse\", \"replace\" or \"resume\"");
}

/// The case a function was given: a Case, or a path to read.
std::shared_ptr<Case> as_case(const py::object& c) {
    if (py::isinstance<Case>(c)) return c.cast<std::shared_ptr<Case>>();
    const std::string path = py::str(c);
    return case_from_text(read_file(path), path);
}

/// The case text with values replaced (or added) at dotted keys, e.g. {"genesis.diameter_m": 0.008}.
std::string with_values(const Case& c, const py::dict& values) {
    toml::table root = parse_toml(c.text, c.path);
    for (const auto& [k, v] : values) {
        const std::string key = py::str(k);
        std::vector<std::string> parts;
        std::istringstream in(key);
        for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
        if (parts.empty()) throw InputError(c.path, 0, key, "an empty key");
        toml::table* t = &root;
        for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
            if (!t->contains(parts[i])) t->insert(parts[i], toml::table{});
            t = t->get_as<toml::table>(parts[i]);
            if (!t) throw InputError(c.path, 0, key, "'" + parts[i] + "' is not a table");
        }
        const py::handle value = v;
        if (py::isinstance<py::bool_>(value)) t->insert_or_assign(parts.back(), value.cast<bool>());
        else if (py::isinstance<py::int_>(value)) t->insert_or_assign(parts.back(), value.cast<std::int64_t>());
        else if (py::isinstance<py::float_>(value)) t->insert_or_assign(parts.back(), value.cast<double>());
        else if (py::isinstance<py::str>(value)) t->insert_or_assign(parts.back(), value.cast<std::string>());
        else throw InputError(c.path, 0, key, "a value must be a bool, an int, a float or a str");
    }
    std::ostringstream os;
    os << root << "\n";
    return os.str();
}

/// Runs a plain or lab-test case into out as `crushlab run` does; returns summary.json as a dict (a
/// "stopped" one at stop_at_step, as `--stop-at-step`).
py::object run(const py::object& case_like, const std::string& out, int threads, bool progress, const std::string& existing,
               const std::string& cache, std::uint64_t stop_at_step) {
    const std::shared_ptr<Case> c = as_case(case_like);
    const ExistingRun policy = existing_policy(existing);
    checked_threads(threads);
    std::string summary;
    {
        py::gil_scoped_release release;
        try {
            if (c->lab) {
                LabRunOptions o;
                o.out_dir = out, o.threads = threads, o.progress = progress, o.cache_dir = cache, o.existing = policy;
                o.stop_at_step = stop_at_step;
                summary = run_lab(*c->lab, o).dump();
            } else {
                RunOptions o;
                o.out_dir = out, o.threads = threads, o.progress = progress, o.existing = policy;
                o.stop_at_step = stop_at_step;
                run_case(*c->plain, o);
                summary = read_file((std::filesystem::path(out) / "summary.json").string());
            }
        } catch (const RunInterrupted& e) {
            if (e.signal != 0) throw;  // a signal: KeyboardInterrupt
            summary = read_file((std::filesystem::path(out) / "summary.json").string());
        }
    }
    return to_python(summary);
}

/// A specimen held by Python (genesis, or a .clb file).
struct PySpecimen {
    Specimen specimen;
    std::string source;
};

py::array_t<double> vec3_copy(const std::vector<BallSpec>& balls, Vec3 BallSpec::*field) {
    py::array_t<double> a({static_cast<py::ssize_t>(balls.size()), py::ssize_t{3}});
    auto v = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < balls.size(); ++i)
        for (int k = 0; k < 3; ++k) v(static_cast<py::ssize_t>(i), k) = (balls[i].*field)[k];
    return a;
}

py::dict anova_row(const AnovaRow& r) {
    py::dict d;
    d["factor"] = r.factor, d["ss"] = r.ss, d["df"] = r.df, d["ms"] = r.ms, d["f"] = r.f, d["p"] = r.p;
    d["contribution"] = r.contribution, d["range"] = r.range, d["significant"] = r.significant;
    d["level_means"] = py::array_t<double>(static_cast<py::ssize_t>(r.level_means.size()), r.level_means.data());
    return d;
}

}  // namespace
}  // namespace crushlab::python

PYBIND11_MODULE(_crushlab, m) {
    using namespace crushlab;
    using namespace crushlab::python;
    m.doc() = "crushlab: bonded-particle DEM of rock breakage (docs/python.md)";
    m.attr("__version__") = CRUSHLAB_VERSION;

    case_error = PyErr_NewExceptionWithDoc("crushlab.CaseError",
                                           "Bad input: a case, specimen, checkpoint or argument; file, line and key name where.",
                                           PyExc_ValueError, nullptr);
    physics_error = PyErr_NewExceptionWithDoc("crushlab.PhysicsError", "A lab test stopped by a physics guard.",
                                              PyExc_RuntimeError, nullptr);
    m.attr("CaseError") = py::handle(case_error);
    m.attr("PhysicsError") = py::handle(physics_error);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) {
            py::object error = py::reinterpret_borrow<py::object>(case_error)(e.what());
            error.attr("file") = e.file();
            error.attr("line") = e.line();
            error.attr("key") = e.key();
            PyErr_SetObject(case_error, error.ptr());
        } catch (const RunInterrupted& e) {
            PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
        } catch (const PhysicsFailure& e) {
            PyErr_SetString(physics_error, e.what());
        }
    });

    m.def("set_threads", [](int n) { set_thread_count(checked_threads(n)); }, py::arg("threads"),
          "Sets the OpenMP threads of the following steps (0: all cores). Results do not depend on it.");
    m.def("threads", &thread_count, "The OpenMP threads steps use.");

    py::class_<Case, std::shared_ptr<Case>>(m, "Case", "A validated case file (plain or lab test).")
        .def_readonly("path", &Case::path, "The file it came from (\"<string>\" for a text).")
        .def_readonly("text", &Case::text, "Its TOML text.")
        .def_property_readonly("kind", [](const Case& c) -> std::string { return c.lab ? lab_test_name(c.lab->test.kind) : "plain"; },
                               "\"plain\", or the lab test: \"ucs\", \"brazilian\", \"ball_plane\".")
        .def_property_readonly("title", [](const Case& c) { return c.lab ? c.lab->title : c.plain->title; })
        .def("with_values", [](const Case& c, const py::dict& values) { return case_from_text(with_values(c, values), c.path); },
             py::arg("values"), "A new case: this text with values set at dotted keys ({\"genesis.diameter_m\": 0.008}), validated.")
        .def("__repr__", [](const Case& c) { return "<crushlab.Case " + c.path + ">"; });
    m.def("read_case", [](const std::string& path) { return case_from_text(read_file(path), path); }, py::arg("path"),
          "Reads and validates a case file; a bad one raises CaseError naming file, line, key and what is allowed.");
    m.def("parse_case", &case_from_text, py::arg("text"), py::arg("path") = "<string>",
          "Validates a case from its TOML text (path names it in messages and resolves relative files).");
    m.def("paper_case", [](const std::string& test, bool quick, std::uint64_t seed) {
              return case_from_text(paper_case_text(test, quick, seed), "examples/gypsum/" + test + ".toml");
          }, py::arg("test"), py::arg("quick") = false, py::arg("seed") = 0,
          "The paper's case of a test (\"ucs\", \"brazilian\", \"ball_plane\"), as `crushlab paper` runs it.");
    m.def("run_case", &run, py::arg("case"), py::arg("out"), py::arg("threads") = 0, py::arg("progress") = false,
          py::arg("existing") = "refuse", py::arg("cache") = "", py::arg("stop_at_step") = 0,
          "Runs a case (Case or path) to its end as `crushlab run` does, writing the same run directory; "
          "returns summary.json as a dict. stop_at_step > 0: stops once that step is done, with a checkpoint "
          "and a \"stopped\" summary (`--stop-at-step`); existing=\"resume\" continues it.");

    py::class_<PySpecimen, std::shared_ptr<PySpecimen>>(m, "Specimen", "A bonded specimen (genesis or a .clb file).")
        .def_readonly("source", &PySpecimen::source, "Where it came from.")
        .def_property_readonly("balls", [](const PySpecimen& s) { return s.specimen.balls.size(); }, "Number of balls.")
        .def_property_readonly("joints", [](const PySpecimen& s) { return s.specimen.joints.size(); }, "Number of flat joints.")
        .def_property_readonly("parallel_bonds", [](const PySpecimen& s) { return s.specimen.bonds.size(); },
                               "Number of parallel bonds.")
        .def_property_readonly("bonded_model", [](const PySpecimen& s) { return std::string(bonded_model_table(s.specimen.model)); },
                               "\"flat_joint\" or \"parallel_bond\".")
        .def("info", [](const PySpecimen& s) { return to_python(report_json(s.specimen).dump()); },
             "The genesis report (`crushlab info --json`) as a dict.")
        .def("save", [](const PySpecimen& s, const std::string& path) { write_specimen(path, s.specimen); }, py::arg("path"),
             "Writes the specimen as a .clb file.")
        .def("positions", [](const PySpecimen& s) { return vec3_copy(s.specimen.balls, &BallSpec::position_m); },
             "Ball centres [m], shape (n, 3), a copy.")
        .def("radii", [](const PySpecimen& s) {
                 py::array_t<double> a(static_cast<py::ssize_t>(s.specimen.balls.size()));
                 for (std::size_t i = 0; i < s.specimen.balls.size(); ++i) a.mutable_at(static_cast<py::ssize_t>(i)) = s.specimen.balls[i].radius_m;
                 return a;
             }, "Ball radii [m], a copy.")
        .def("ids", [](const PySpecimen& s) {
                 py::array_t<std::uint64_t> a(static_cast<py::ssize_t>(s.specimen.balls.size()));
                 for (std::size_t i = 0; i < s.specimen.balls.size(); ++i) a.mutable_at(static_cast<py::ssize_t>(i)) = s.specimen.balls[i].id;
                 return a;
             }, "Ball ids, a copy.");
    m.def("load_specimen", [](const std::string& path) {
              auto s = std::make_shared<PySpecimen>();
              s->specimen = read_specimen(path);
              s->source = path;
              return s;
          }, py::arg("path"), "Reads and verifies a .clb specimen file.");
    m.def("genesis", [](const std::string& path, const std::optional<std::string>& text, std::optional<std::uint64_t> seed,
                        int threads, bool progress) {
              GenesisSpec spec = text ? parse_genesis_case(*text, path) : load_genesis_case(path);
              if (seed) set_genesis_seed(spec, *seed);
              checked_threads(threads);
              auto s = std::make_shared<PySpecimen>();
              s->source = path;
              py::gil_scoped_release release;
              set_thread_count(threads);
              s->specimen = run_genesis(spec, [&](const std::string& stage, const std::string& detail) {
                  if (progress) std::fprintf(stderr, "  %-8s %s\n", stage.c_str(), detail.c_str());
              });
              return s;
          }, py::arg("path") = "<string>", py::kw_only(), py::arg("text") = py::none(), py::arg("seed") = py::none(),
          py::arg("threads") = 0, py::arg("progress") = false,
          "Builds the specimen of a genesis case (a file, or its text), with another seed if given.");

    m.def("design_names", &orthogonal_array_names, "The orthogonal arrays: L9, L18, L27.");
    m.def("design", [](const std::string& name) {
              const OrthogonalArray a = orthogonal_array(name);
              py::array_t<int> levels({static_cast<py::ssize_t>(a.runs()), static_cast<py::ssize_t>(a.columns())});
              auto v = levels.mutable_unchecked<2>();
              for (std::size_t r = 0; r < a.runs(); ++r)
                  for (std::size_t j = 0; j < a.columns(); ++j) v(static_cast<py::ssize_t>(r), static_cast<py::ssize_t>(j)) = a.level[r][j];
              return levels;
          }, py::arg("name"), "An orthogonal array's levels (0, 1, 2), shape (runs, columns).");
    m.def("anova", [](const std::string& runs_csv, const std::optional<std::string>& out, double alpha, bool progress) {
              const RunsTable t = read_runs_csv(runs_csv);
              const RunsAnova a = analyse_runs(t, alpha, runs_csv);
              if (out) anova_command(runs_csv, *out, alpha, progress);
              py::list tables;
              for (std::size_t k = 0; k < a.tables.size(); ++k) {
                  const AnovaTable& at = a.tables[k];
                  py::dict d;
                  d["response"] = at.response;
                  py::list factors;
                  for (const AnovaRow& r : at.factors) factors.append(anova_row(r));
                  d["factors"] = factors, d["error"] = anova_row(at.error);
                  d["total_ss"] = at.total_ss, d["total_df"] = at.total_df, d["grand_mean"] = at.grand_mean;
                  d["alpha"] = at.alpha, d["f_critical"] = at.f_critical, d["observations"] = at.observations;
                  d["seed_cov_mean"] = a.seed_cov_mean[k], d["seed_cov_max"] = a.seed_cov_max[k];
                  tables.append(d);
              }
              return tables;
          }, py::arg("runs_csv"), py::arg("out") = py::none(), py::arg("alpha") = 0.05, py::arg("progress") = false,
          "The main-effects ANOVA of a runs table (runs.csv), one dict per response; with out, also "
          "`crushlab anova`'s files and plots there.");
    m.def("_set_run_executable", &set_run_executable, py::arg("path"));
    m.def("_run_executable", &run_executable);
    m.def("_calibrate", [](const std::string& file, const std::string& out, int jobs, const std::string& existing,
                           bool retry_failed, const std::string& cache, bool progress) {
              CalibrateOptions o;
              o.file = file, o.out_dir = out, o.jobs = jobs, o.existing = existing_policy(existing);
              o.retry_failed = retry_failed, o.cache_dir = cache, o.progress = progress;
              py::gil_scoped_release release;
              return calibrate_command(o);
          });
    m.def("_fit", [](const std::string& file, const std::string& out, const std::string& design, int jobs,
                     const std::string& existing, const std::string& cache, bool progress) {
              FitOptions o;
              o.file = file, o.out_dir = out, o.design_dir = design, o.jobs = jobs, o.existing = existing_policy(existing);
              o.cache_dir = cache, o.progress = progress;
              py::gil_scoped_release release;
              return fit_command(o);
          });

    bind_simulation(m);
}
