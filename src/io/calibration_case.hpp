#pragma once
/// \file The calibration file (examples/gypsum/calibrate.toml; docs/calibration.md): its design, base cases,
/// factors, targets and fit settings, validated, and the key-path helpers the calibration's case texts use.
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/flat_joint_parameters.hpp"
#include "contact/parallel_bond_parameters.hpp"
#include "io/toml_reader.hpp"

namespace crushlab {

struct CalibrationFactor {
    std::string key;             ///< case-file key path, e.g. flat_joint.effective_modulus_pa
    std::string label;           ///< short name for tables and plots (default: the last key part)
    std::vector<double> levels;  ///< three values
    bool integer = false;        ///< the key is an integer in the base case
    double fit_min = 0, fit_max = 0;  ///< the fit's bounds
};

/// A calibration file (examples/gypsum/calibrate.toml), validated.
struct CalibrationSpec {
    std::string path, title, text;
    std::string design = "L27";
    std::vector<std::uint64_t> seeds{1};
    double alpha = 0.05;
    std::vector<std::string> tests{"ucs", "brazilian"};
    bool reuse_specimens = true;       ///< asked for; effective only when every factor is a material key
    std::map<std::string, std::string> base_text;  ///< per test: the base lab case (TOML)
    std::map<std::string, std::string> base_name;  ///< per test: where it came from
    std::vector<CalibrationFactor> factors;
    std::vector<std::string> target_keys;          ///< responses with a target, in calibration_responses order
    std::vector<double> target_values, tolerances;
    std::vector<bool> absolute;
    // The fit.
    int fit_max_runs = 16;
    std::vector<std::uint64_t> fit_seeds{1};         ///< each iteration's point runs with these (their mean counts)
    std::vector<std::uint64_t> confirm_seeds{1, 2, 3};

    /// True when the packing does not depend on any factor (every factor is a flat-joint material key).
    bool packing_independent() const;
};

/// Parses and validates a calibration file. paper_base(test) gives the built-in base case of a test ("ucs",
/// "brazilian") where the file names none. Throws InputError naming the file, line and key.
CalibrationSpec parse_calibration(const std::string& text, const std::string& path,
                                  const std::function<std::string(const std::string& test)>& paper_base);

namespace calibration_detail {

/// A factor key that is a material row of a bonded model's parameter table ("flat_joint.<key>",
/// "parallel_bond.<key>").
inline bool is_material_key(const std::string& key) {
    if (key.rfind("flat_joint.", 0) == 0) {
        const FlatJointParameter* q = flat_joint_parameter(key.substr(11));
        return q && q->material;
    }
    if (key.rfind("parallel_bond.", 0) == 0) {
        const ParallelBondParameter* q = parallel_bond_parameter(key.substr(14));
        return q && q->material;
    }
    return false;
}

/// The test whose summary carries a response.
inline std::string test_of_response(const std::string& r) { return r == "tensile_strength_pa" ? "brazilian" : "ucs"; }

inline std::vector<std::string> split_path(const std::string& key) {
    std::vector<std::string> parts;
    std::string part;
    std::istringstream in(key);
    while (std::getline(in, part, '.')) parts.push_back(part);
    return parts;
}

/// The table holding the last part of key in root (nullptr if a part is missing or not a table).
inline toml::table* parent_table(toml::table& root, const std::vector<std::string>& parts) {
    toml::table* t = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        t = t->get_as<toml::table>(parts[i]);
        if (!t) return nullptr;
    }
    return t;
}

inline void set_number(toml::table& root, const std::string& key, double value, bool integer) {
    const auto parts = split_path(key);
    toml::table* t = parent_table(root, parts);
    if (!t) throw std::logic_error("no table for " + key);
    if (integer) t->insert_or_assign(parts.back(), static_cast<std::int64_t>(std::llround(value)));
    else t->insert_or_assign(parts.back(), value);
}

}  // namespace calibration_detail

}  // namespace crushlab
