/// \file crushlab.Simulation and crushlab.Wall (docs/python.md): the engine of a case or a specimen, stepped
/// from Python. Per-ball arrays are NumPy views of the engine's own storage (no copy); joints and cracks are
/// arrays built on request. The GIL is released while the engine steps; signals are checked between chunks
/// of steps, so Ctrl-C raises KeyboardInterrupt at a step boundary and the simulation stays usable.
#include <chrono>
#include <cmath>
#include <filesystem>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "session/checkpoint.hpp"
#include "session/run_lab.hpp"
#include "core/binary_archive.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "io/case_build.hpp"
#include "io/run_directory.hpp"
#include "io/specimen_file.hpp"
#include "io/vtk_writer.hpp"
#include "python/bindings.hpp"

namespace crushlab::python {
namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "the NumPy views read Vec3 as three packed doubles");

/// The longest stretch [s] the engine steps without the GIL before signals are checked.
constexpr double kSignalCheckInterval_s = 0.05;

/// A Simulation owned by Python: built from a plain case, a lab-test case (its specimen and platens) or a
/// specimen, with the crack events of every step it took.
class PySimulation {
public:
    explicit PySimulation(const Case& c, const std::string& cache, bool progress) : path_(c.path) {
        if (c.lab) {
            rig_ = std::make_unique<LabRig>(*c.lab, cache, progress);
            sim_ = &rig_->sim;
            hash_ = c.lab->text_hash;
        } else {
            own_ = std::make_unique<Simulation>(build_simulation(*c.plain));
            sim_ = own_.get();
            hash_ = c.plain->text_hash;
        }
    }
    PySimulation(const Specimen& s, const SimulationSettings& settings, const std::string& source) : path_(source) {
        own_ = std::make_unique<Simulation>(settings);
        sim_ = own_.get();
        for (const BallSpec& b : s.balls) sim_->balls().add(b);
        adopt_specimen_bonds(*sim_, s);
    }

    Simulation& sim() { return *sim_; }
    const std::vector<CrackEvent>& cracks() const { return cracks_; }

    /// Steps up to n steps without the GIL, at most kSignalCheckInterval_s of wall time; returns the steps taken.
    std::uint64_t step_chunk(std::uint64_t n) {
        py::gil_scoped_release release;
        const auto start = std::chrono::steady_clock::now();
        std::uint64_t k = 0;
        while (k < n) {
            sim_->step();
            const auto& events = sim_->step_cracks();
            cracks_.insert(cracks_.end(), events.begin(), events.end());
            ++k;
            if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > kSignalCheckInterval_s) break;
        }
        return k;
    }

    void save(const std::string& path) const {
        BinaryWriter w;
        sim_->save_state(w);
        w.put_vector(cracks_);
        write_checkpoint_file(path, hash_, "python", w);
    }
    void restore(const std::string& path) {
        const std::string bytes = read_file(path);
        try {
            BinaryReader r = open_checkpoint(bytes, path, hash_, "python", path_);
            sim_->load_state(r);
            std::vector<CrackEvent> events;
            r.get_vector(events);
            if (!r.done()) r.fail("it has data after its last section");
            cracks_ = std::move(events);
        } catch (const InputError&) {
            throw;
        } catch (const std::exception& e) {
            throw InputError(path, 0, "", std::string("cannot restore: ") + e.what());
        }
    }

private:
    std::string path_;
    std::uint64_t hash_ = 0;
    std::unique_ptr<Simulation> own_;
    std::unique_ptr<LabRig> rig_;
    Simulation* sim_ = nullptr;
    std::vector<CrackEvent> cracks_;
};

/// A view of n Vec3 as an (n, 3) float64 array that keeps owner alive.
py::array vec3_view(std::vector<Vec3>& v, const py::object& owner, bool writeable) {
    py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size()), py::ssize_t{3}},
                {static_cast<py::ssize_t>(sizeof(Vec3)), static_cast<py::ssize_t>(sizeof(double))},
                reinterpret_cast<double*>(v.data()), owner);
    if (!writeable) a.attr("setflags")(py::arg("write") = false);
    return a;
}

template <class T>
py::array scalar_view(std::vector<T>& v, const py::object& owner, bool writeable) {
    py::array a(py::dtype::of<T>(), {static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), owner);
    if (!writeable) a.attr("setflags")(py::arg("write") = false);
    return a;
}

py::array_t<double> vec3_array(const Vec3& v) {
    py::array_t<double> a(3);
    for (int k = 0; k < 3; ++k) a.mutable_at(k) = v[k];
    return a;
}

Vec3 as_vec3(const py::array_t<double, py::array::c_style | py::array::forcecast>& a, const char* what) {
    if (a.size() != 3) throw InputError("", 0, what, "needs 3 components");
    return {a.at(0), a.at(1), a.at(2)};
}

/// A wall of a simulation, by index; holds the simulation alive.
struct PyWall {
    py::object owner;
    PySimulation* sim;
    std::size_t index;
    Wall& wall() const { return sim->sim().walls()[index]; }
};

py::dict joint_arrays(Simulation& sim) {
    const JointTable& t = sim.joints();
    const BallStore& b = sim.balls();
    const auto n = static_cast<py::ssize_t>(t.size());
    py::array_t<std::uint64_t> id1(n), id2(n);
    py::array_t<std::int32_t> bonded(n), state(n);
    py::array_t<bool> active(n);
    py::array_t<double> normal_force(n), force({n, py::ssize_t{3}}), shear({n, py::ssize_t{3}}), normal({n, py::ssize_t{3}}),
        moment({n, py::ssize_t{3}});
    auto f = force.mutable_unchecked<2>(), s = shear.mutable_unchecked<2>(), nn = normal.mutable_unchecked<2>(),
         mm = moment.mutable_unchecked<2>();
    const int e = t.elements_per_joint;
    for (py::ssize_t k = 0; k < n; ++k) {
        const auto j = static_cast<std::size_t>(k);
        id1.mutable_at(k) = b.id[t.ball1[j]];
        id2.mutable_at(k) = b.id[t.ball2[j]];
        active.mutable_at(k) = t.active[j] != 0;
        const int be = t.active[j] ? t.bonded_elements[j] : 0;
        bonded.mutable_at(k) = be;
        state.mutable_at(k) = !t.active[j] ? 3 : be == e ? 0 : be > 0 ? 1 : 2;
        double sum = 0;
        if (t.active[j])
            for (int m = 0; m < e; ++m) sum += element_normal_force(t, j, m);
        normal_force.mutable_at(k) = sum;
        const Vec3 along = t.normal[j] * dot(t.force[j], t.normal[j]);
        for (int c = 0; c < 3; ++c) {
            f(k, c) = t.force[j][c];
            s(k, c) = t.force[j][c] - along[c];
            nn(k, c) = t.normal[j][c];
            mm(k, c) = t.moment2[j][c];
        }
    }
    py::dict d;
    d["ball1_id"] = id1, d["ball2_id"] = id2, d["active"] = active, d["bonded_elements"] = bonded, d["state"] = state;
    d["normal_force_n"] = normal_force, d["force_n"] = force, d["shear_force_n"] = shear, d["normal"] = normal;
    d["moment_n_m"] = moment, d["elements_per_joint"] = e;
    return d;
}

py::dict crack_arrays(const std::vector<CrackEvent>& all, std::uint64_t since_step) {
    std::vector<const CrackEvent*> events;
    for (const CrackEvent& c : all)
        if (c.step >= since_step) events.push_back(&c);
    const auto n = static_cast<py::ssize_t>(events.size());
    py::array_t<std::uint64_t> step(n), id1(n), id2(n);
    py::array_t<std::uint32_t> joint(n);
    py::array_t<std::int32_t> element(n), mode(n);
    py::array_t<double> time(n), size(n), sigma(n), bending(n), tau(n), energy(n), position({n, py::ssize_t{3}}), normal({n, py::ssize_t{3}});
    auto p = position.mutable_unchecked<2>(), nn = normal.mutable_unchecked<2>();
    for (py::ssize_t k = 0; k < n; ++k) {
        const CrackEvent& c = *events[static_cast<std::size_t>(k)];
        step.mutable_at(k) = c.step, time.mutable_at(k) = c.time_s, joint.mutable_at(k) = c.joint;
        id1.mutable_at(k) = c.ball1, id2.mutable_at(k) = c.ball2, element.mutable_at(k) = c.element;
        mode.mutable_at(k) = c.mode == CrackMode::Shear ? 1 : 0;
        size.mutable_at(k) = c.size_m, sigma.mutable_at(k) = c.sigma_pa, bending.mutable_at(k) = c.sigma_bending_pa, tau.mutable_at(k) = c.tau_pa, energy.mutable_at(k) = c.energy_j;
        for (int a = 0; a < 3; ++a) p(k, a) = c.position_m[a], nn(k, a) = c.normal[a];
    }
    py::dict d;
    d["step"] = step, d["time_s"] = time, d["joint"] = joint, d["ball1_id"] = id1, d["ball2_id"] = id2;
    d["element"] = element, d["mode"] = mode, d["position_m"] = position, d["normal"] = normal, d["size_m"] = size;
    d["sigma_pa"] = sigma, d["sigma_bending_pa"] = bending, d["tau_pa"] = tau, d["energy_j"] = energy;
    return d;
}

/// The FixedDof bits of a component list ("vx", "vy", "vz", "wx", "wy", "wz").
std::uint8_t fixed_bits(const std::vector<std::string>& components) {
    std::uint8_t bits = 0;
    const char* names[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
    for (const std::string& c : components) {
        int k = 0;
        while (k < 6 && c != names[k]) ++k;
        if (k == 6) throw InputError("", 0, "components", "\"" + c + "\" is not a component: give vx, vy, vz, wx, wy or wz");
        bits = static_cast<std::uint8_t>(bits | (1u << k));
    }
    return bits;
}

}  // namespace

void bind_simulation(py::module_& m) {
    py::class_<PyWall>(m, "Wall", "A wall of a Simulation (a live handle: reads and writes go to the engine).")
        .def_property_readonly("name", [](const PyWall& w) { return w.wall().name; })
        .def_property_readonly("index", [](const PyWall& w) { return w.index; })
        .def_property("position_m", [](const PyWall& w) { return vec3_array(w.wall().point_m); },
                      [](PyWall& w, const py::array_t<double, py::array::c_style | py::array::forcecast>& p) {
                          w.wall().point_m = as_vec3(p, "position_m");
                      }, "Its point (a plane's point, a platen's centre) [m]; set to move it (the neighbour search follows).")
        .def_property("velocity_m_per_s", [](const PyWall& w) { return vec3_array(w.wall().velocity_m_per_s); },
                      [](PyWall& w, const py::array_t<double, py::array::c_style | py::array::forcecast>& v) {
                          w.wall().velocity_m_per_s = as_vec3(v, "velocity_m_per_s");
                      }, "Its prescribed translation velocity [m/s].")
        .def_property_readonly("normal", [](const PyWall& w) { return vec3_array(w.wall().normal); }, "Unit normal, towards the balls.")
        .def_property_readonly("force_n", [](const PyWall& w) { return vec3_array(w.wall().force_n); },
                               "Force the balls exerted on it in the last step [N].")
        .def_property_readonly("normal_force_n", [](const PyWall& w) { return w.wall().normal_force_n(); },
                               "Normal force, positive when the balls push it [N].")
        .def_property_readonly("displacement_m", [](const PyWall& w) {
            return vec3_array(w.wall().point_m - w.wall().start_point_m); }, "Travel since it was added [m].")
        .def("__repr__", [](const PyWall& w) { return "<crushlab.Wall " + w.wall().name + ">"; });

    py::class_<PySimulation>(m, "Simulation", "The DEM engine of a case or a specimen, stepped from Python.")
        .def(py::init([](const py::object& c, const std::string& cache, bool progress) {
                 const std::shared_ptr<Case> k = py::isinstance<Case>(c) ? c.cast<std::shared_ptr<Case>>()
                                                                         : case_from_text(read_file(py::str(c)), py::str(c));
                 py::gil_scoped_release release;  // a lab case may run genesis (minutes)
                 return std::make_unique<PySimulation>(*k, cache, progress);
             }), py::arg("case"), py::arg("cache") = "", py::arg("progress") = false,
             "From a case (Case or path): a plain case's scene with its joints; a lab-test case's specimen (from its "
             "file, the cache or genesis) with the test's platens set up.")
        .def_static("from_specimen", [](const std::string& path, double damping, double time_step_factor, double time_step_s) {
                        const Specimen s = read_specimen(path);
                        SimulationSettings settings;
                        settings.damping = damping, settings.time_step_factor = time_step_factor;
                        settings.fixed_time_step_s = time_step_s;
                        settings.linear = specimen_linear(s);
                        return std::make_unique<PySimulation>(s, settings, path);
                    }, py::arg("path"), py::arg("damping") = 0.0, py::arg("time_step_factor") = 0.8, py::arg("time_step_s") = 0.0,
                    "From a .clb specimen file: its balls and joints, no walls; unbonded contacts take the material's "
                    "E*, kappa*, mu.")
        .def("step", [](py::object self, std::uint64_t n, const py::object& callback, std::uint64_t every) {
                 PySimulation& s = self.cast<PySimulation&>();
                 if (callback.is_none()) every = 0;  // `every` paces a callback only
                 else if (every == 0) every = 1;
                 std::uint64_t done = 0;
                 while (done < n) {
                     std::uint64_t chunk = n - done;
                     if (every) chunk = std::min(chunk, every - s.sim().step_count() % every);
                     done += s.step_chunk(chunk);
                     if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                     if (every && s.sim().step_count() % every == 0) {
                         const py::object stop = callback(self);
                         if (py::isinstance<py::bool_>(stop) && stop.cast<bool>()) break;
                     }
                 }
                 return done;
             }, py::arg("n") = 1, py::arg("callback") = py::none(), py::arg("every") = 0,
             "Steps n steps (the GIL released). callback(sim) after every `every` steps (by step count); it "
             "returns True to stop; its exception stops and propagates. Returns the steps taken.")
        .def_property_readonly("step_count", [](PySimulation& s) { return s.sim().step_count(); }, "Steps taken.")
        .def_property_readonly("time_s", [](PySimulation& s) { return s.sim().time_s(); }, "Simulated time [s].")
        .def_property_readonly("time_step_s", [](PySimulation& s) { return s.sim().time_step_s(); },
                               "The time step the next step uses [s].")
        .def_property("threads", [](const PySimulation&) { return thread_count(); },
                      [](PySimulation&, int n) { set_thread_count(checked_threads(n)); },
                      "OpenMP threads of the next steps (process-wide, as crushlab.set_threads; 0: all cores).")
        .def_property_readonly("ball_count", [](PySimulation& s) { return s.sim().balls().size(); })
        .def("kinetic_energy_j", [](PySimulation& s) { return s.sim().kinetic_energy_j(); }, "Sum of 1/2 m v^2 + 1/2 I w^2 [J].")
        .def("elastic_energy_j", [](PySimulation& s) { return s.sim().elastic_energy_j(); }, "Elastic energy of the contacts [J].")
        .def("joint_energy_j", [](PySimulation& s) { return s.sim().joint_energy_j(); }, "Elastic energy of the joints [J].")
        .def("touching_contacts", [](PySimulation& s) { return s.sim().touching_contacts(); })
        .def("joint_counts", [](PySimulation& s) {
                 const JointCounts& c = s.sim().joint_counts();
                 py::dict d;
                 d["installed"] = c.installed, d["bonded"] = c.bonded, d["gapped"] = c.gapped, d["slit"] = c.slit;
                 d["deleted"] = c.deleted, d["bonded_elements"] = c.bonded_elements;
                 d["cracks_tension"] = c.cracks_tension, d["cracks_shear"] = c.cracks_shear;
                 d["slip_work_j"] = c.slip_work_j, d["breakage_energy_j"] = c.breakage_energy_j;
                 return d;
             }, "Running totals of the flat joints.")
        // Per-ball views of the engine's arrays (index order; ids in `ids`). Read-only where a write would
        // break an invariant: a ball's mass follows its radius, forces are the last step's results.
        .def_property_readonly("ids", [](py::object self) { return scalar_view(self.cast<PySimulation&>().sim().balls().id, self, false); })
        .def_property_readonly("positions", [](py::object self) { return vec3_view(self.cast<PySimulation&>().sim().balls().position, self, false); })
        .def_property_readonly("velocities", [](py::object self) { return vec3_view(self.cast<PySimulation&>().sim().balls().velocity, self, true); })
        .def_property_readonly("spins", [](py::object self) { return vec3_view(self.cast<PySimulation&>().sim().balls().spin, self, true); })
        .def_property_readonly("forces", [](py::object self) { return vec3_view(self.cast<PySimulation&>().sim().balls().force, self, false); })
        .def_property_readonly("moments", [](py::object self) { return vec3_view(self.cast<PySimulation&>().sim().balls().moment, self, false); })
        .def_property_readonly("applied_forces", [](py::object self) { return vec3_view(self.cast<PySimulation&>().sim().balls().applied_force, self, true); })
        .def_property_readonly("applied_moments", [](py::object self) { return vec3_view(self.cast<PySimulation&>().sim().balls().applied_moment, self, true); })
        .def_property_readonly("radii", [](py::object self) { return scalar_view(self.cast<PySimulation&>().sim().balls().radius, self, false); })
        .def_property_readonly("masses", [](py::object self) { return scalar_view(self.cast<PySimulation&>().sim().balls().mass, self, false); })
        .def_property_readonly("fixed", [](py::object self) { return scalar_view(self.cast<PySimulation&>().sim().balls().fixed, self, false); },
                               "FixedDof bits per ball (1 vx, 2 vy, 4 vz, 8 wx, 16 wy, 32 wz); set with fix().")
        .def("index_of", [](PySimulation& s, std::uint64_t id) {
                 const auto i = s.sim().balls().index_of(id);
                 if (!i) throw py::key_error("no ball with id " + std::to_string(id));
                 return *i;
             }, py::arg("id"))
        .def("fix", [](PySimulation& s, const std::vector<std::size_t>& indices, const std::vector<std::string>& components, bool fix) {
                 const std::uint8_t bits = fixed_bits(components);
                 BallStore& b = s.sim().balls();
                 for (std::size_t i : indices) {
                     if (i >= b.size()) throw py::index_error("ball index " + std::to_string(i) + " out of range");
                     b.fixed[i] = static_cast<std::uint8_t>(fix ? (b.fixed[i] | bits) : (b.fixed[i] & ~bits));
                 }
             }, py::arg("indices"), py::arg("components"), py::arg("fix") = true,
             "Holds (fix=True) or frees velocity components of balls at their present value: vx vy vz wx wy wz. "
             "Write velocities/spins to prescribe the held value.")
        .def_property_readonly("walls", [](py::object self) {
                 PySimulation& s = self.cast<PySimulation&>();
                 std::vector<PyWall> walls;
                 for (std::size_t w = 0; w < s.sim().walls().size(); ++w) walls.push_back({self, &s, w});
                 return walls;
             }, "The walls, in case order (a lab test: its platens).")
        .def("wall", [](py::object self, const std::string& name) {
                 PySimulation& s = self.cast<PySimulation&>();
                 for (std::size_t w = 0; w < s.sim().walls().size(); ++w)
                     if (s.sim().walls()[w].name == name) return PyWall{self, &s, w};
                 throw py::key_error("no wall named " + name);
             }, py::arg("name"))
        .def("joints", [](PySimulation& s) { return joint_arrays(s.sim()); },
             "Every installed joint as arrays (copies, built now): ball ids, active, bonded elements, state (0 intact, "
             "1 partly broken, 2 none bonded, 3 deleted), normal force (tension-positive) [N], force on ball2 [N], "
             "its shear part [N], normal, moment on ball2 [N m].")
        .def("cracks", [](const PySimulation& s, std::uint64_t since) { return crack_arrays(s.cracks(), since); },
             py::arg("since_step") = 0, "The element breaks of steps >= since_step taken by this object, as arrays (copies).")
        .def("save_checkpoint", &PySimulation::save, py::arg("path"),
             "Writes the engine's whole state and the crack log (a sealed file).")
        .def("restore_checkpoint", &PySimulation::restore, py::arg("path"),
             "Restores a checkpoint saved by a simulation built the same way; stepping on is then bitwise the run "
             "that saved it.")
        .def("write_vtk", [](PySimulation& s, const std::string& path) { write_balls_vtu(path, s.sim().balls()); }, py::arg("path"),
             "Writes the balls as a .vtu file, as a run's snapshots.");
}

}  // namespace crushlab::python
