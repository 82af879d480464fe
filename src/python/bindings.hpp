#pragma once
/// \file What the two translation units of the Python module share (docs/python.md): the case a function
/// was given, JSON to Python, and the binding of the Simulation class.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <pybind11/pybind11.h>

#include "io/case_file.hpp"
#include "io/lab_case.hpp"

namespace crushlab::python {

namespace py = pybind11;

/// A validated case file: a plain case or a lab-test case, with its text.
struct Case {
    std::string path;                ///< the file (or "<string>" for a text)
    std::string text;                ///< the TOML text
    std::optional<CaseConfig> plain;  ///< set for a plain case
    std::optional<LabCase> lab;       ///< set for a lab-test case ([test] table)
};

/// Reads and validates a case from its text (InputError → crushlab.CaseError).
std::shared_ptr<Case> case_from_text(const std::string& text, const std::string& path);

/// A JSON value as the Python object json.loads would make of it.
py::object to_python(const std::string& json_text);

/// n when it is a thread count (0: all cores); else InputError (crushlab.CaseError) with key "threads".
int checked_threads(int n);

/// Adds crushlab.Simulation and crushlab.Wall to the module.
void bind_simulation(py::module_& m);

}  // namespace crushlab::python
