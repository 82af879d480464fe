#pragma once
/// \file TableReader: typed, range-checked access to one TOML table that remembers which keys were
/// read, so that every unknown key is an error. Included only by the .cpp files that parse TOML.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/error.hpp"
#include "core/vec3.hpp"

namespace crushlab {

/// An allowed interval for a number, printed in messages.
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false, hi_open = false;

    static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
    static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
    static Range any() { return {}; }
    static Range closed(double a, double b) { return {a, b, false, false}; }
    static Range half_open(double a, double b) { return {a, b, false, true}; }

    bool contains(double v) const {
        if (!std::isfinite(v)) return false;
        const bool above = lo_open ? v > lo : v >= lo;
        const bool below = hi_open ? v < hi : v <= hi;
        return above && below;
    }
    std::string describe() const {
        std::ostringstream s;
        const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
        if (has_lo && has_hi)
            s << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
        else if (has_lo)
            s << (lo_open ? "> " : ">= ") << lo;
        else if (has_hi)
            s << (hi_open ? "< " : "<= ") << hi;
        else
            s << "a finite number";
        return s.str();
    }
};

/// Parses TOML text; a syntax error becomes an InputError with the file and line.
inline toml::table parse_toml(const std::string& text, const std::string& path) {
    try {
        return toml::parse(text, path);
    } catch (const toml::parse_error& e) {
        throw InputError(path, static_cast<int>(e.source().begin.line), "",
                         "is not valid TOML: " + std::string(e.description()));
    }
}

class TableReader {
public:
    TableReader(const toml::table& table, std::string file, std::string prefix)
        : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

    std::string key_path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
    int line_of(const toml::node* n) const { return n ? static_cast<int>(n->source().begin.line) : line(); }
    int line() const { return static_cast<int>(table_.source().begin.line); }
    const std::string& file() const { return file_; }

    [[noreturn]] void fail(const std::string& key, const toml::node* at, const std::string& message) const {
        throw InputError(file_, line_of(at), key_path(key), message);
    }

    bool has(const std::string& key) const { return table_.contains(key); }
    const toml::node* node(const std::string& key) {
        seen_.insert(key);
        return table_.get(key);
    }

    double number(const std::string& key, Range range) {
        const toml::node* n = node(key);
        if (!n) fail(key, nullptr, "is required (" + range.describe() + ")");
        return checked_number(key, *n, range);
    }
    double number_or(const std::string& key, double fallback, Range range) {
        return has(key) ? number(key, range) : (seen_.insert(key), fallback);
    }
    std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi) {
        const toml::node* n = node(key);
        if (!n) fail(key, nullptr, "is required (an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "])");
        return checked_integer(key, *n, lo, hi);
    }
    std::int64_t integer_or(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
        return has(key) ? integer(key, lo, hi) : (seen_.insert(key), fallback);
    }
    bool boolean_or(const std::string& key, bool fallback) {
        const toml::node* n = node(key);
        if (!n) return fallback;
        if (!n->is_boolean()) fail(key, n, "must be true or false (got " + type_name(*n) + ")");
        return *n->value<bool>();
    }
    std::string string(const std::string& key, const std::vector<std::string>& allowed = {}) {
        const toml::node* n = node(key);
        if (!n) fail(key, nullptr, "is required (" + allowed_text(allowed) + ")");
        return checked_string(key, *n, allowed);
    }
    std::string string_or(const std::string& key, const std::string& fallback,
                          const std::vector<std::string>& allowed = {}) {
        return has(key) ? string(key, allowed) : (seen_.insert(key), fallback);
    }
    Vec3 vec3(const std::string& key, Range range = Range::any()) {
        const toml::node* n = node(key);
        if (!n) fail(key, nullptr, "is required (an array of 3 numbers)");
        return checked_vec3(key, *n, range);
    }
    Vec3 vec3_or(const std::string& key, const Vec3& fallback, Range range = Range::any()) {
        return has(key) ? vec3(key, range) : (seen_.insert(key), fallback);
    }
    /// A unit-length direction (normalised; zero vectors are rejected).
    Vec3 direction(const std::string& key) {
        const toml::node* n = node(key);
        const Vec3 v = vec3(key);
        if (norm(v) == 0.0) fail(key, n, "must be a non-zero direction");
        return normalized(v);
    }
    /// An array of numbers, each in range; fallback when absent.
    std::vector<double> numbers_or(const std::string& key, const std::vector<double>& fallback, Range range) {
        const toml::node* n = node(key);
        if (!n) return fallback;
        const toml::array* a = n->as_array();
        if (!a) fail(key, n, "must be an array of numbers " + range.describe() + " (got " + type_name(*n) + ")");
        std::vector<double> out;
        for (const toml::node& e : *a) out.push_back(checked_number(key, e, range));
        return out;
    }
    std::vector<std::string> strings_or(const std::string& key) {
        const toml::node* n = node(key);
        std::vector<std::string> out;
        if (!n) return out;
        const toml::array* a = n->as_array();
        if (!a) fail(key, n, "must be an array of strings (got " + type_name(*n) + ")");
        for (const toml::node& e : *a) {
            if (!e.is_string()) fail(key, &e, "must be an array of strings (an element is " + type_name(e) + ")");
            out.push_back(*e.value<std::string>());
        }
        return out;
    }
    /// A sub-table, or nullptr when absent.
    const toml::table* table(const std::string& key) {
        const toml::node* n = node(key);
        if (!n) return nullptr;
        if (!n->is_table()) fail(key, n, "must be a table (got " + type_name(*n) + ")");
        return n->as_table();
    }
    /// An array of tables ([[key]]), empty when absent.
    std::vector<const toml::table*> tables(const std::string& key) {
        const toml::node* n = node(key);
        std::vector<const toml::table*> out;
        if (!n) return out;
        const toml::array* a = n->as_array();
        if (!a) fail(key, n, "must be an array of tables, written [[" + key_path(key) + "]] (got " + type_name(*n) + ")");
        for (const toml::node& e : *a) {
            if (!e.is_table()) fail(key, &e, "must be an array of tables (an element is " + type_name(e) + ")");
            out.push_back(e.as_table());
        }
        return out;
    }
    /// Throws for the first key that was never read.
    void finish() const {
        for (auto&& [k, v] : table_) {
            const std::string name(k.str());
            if (!seen_.count(name)) {
                std::string known;
                for (const auto& s : seen_) known += (known.empty() ? "" : ", ") + s;
                throw InputError(file_, static_cast<int>(k.source().begin.line ? k.source().begin.line : v.source().begin.line),
                                 key_path(name), "is not a known key here (known: " + known + ")");
            }
        }
    }

    static std::string type_name(const toml::node& n) {
        switch (n.type()) {
            case toml::node_type::table: return "a table";
            case toml::node_type::array: return "an array";
            case toml::node_type::string: return "a string";
            case toml::node_type::integer: return "an integer";
            case toml::node_type::floating_point: return "a float";
            case toml::node_type::boolean: return "a boolean";
            default: return "a date or time";
        }
    }

private:
    double checked_number(const std::string& key, const toml::node& n, Range range) const {
        if (!n.is_number()) fail(key, &n, "must be a number " + range.describe() + " (got " + type_name(n) + ")");
        const double v = *n.value<double>();
        if (!range.contains(v)) {
            std::ostringstream s;
            s << "must be " << range.describe() << " (got " << v << ")";
            fail(key, &n, s.str());
        }
        return v;
    }
    std::int64_t checked_integer(const std::string& key, const toml::node& n, std::int64_t lo, std::int64_t hi) const {
        const std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        if (!n.is_integer()) fail(key, &n, "must be " + allowed + " (got " + type_name(n) + ")");
        const std::int64_t v = *n.value<std::int64_t>();
        if (v < lo || v > hi) fail(key, &n, "must be " + allowed + " (got " + std::to_string(v) + ")");
        return v;
    }
    std::string checked_string(const std::string& key, const toml::node& n, const std::vector<std::string>& allowed) const {
        if (!n.is_string()) fail(key, &n, "must be a string (" + allowed_text(allowed) + "; got " + type_name(n) + ")");
        std::string v = *n.value<std::string>();
        if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end())
            fail(key, &n, "must be " + allowed_text(allowed) + " (got \"" + v + "\")");
        return v;
    }
    Vec3 checked_vec3(const std::string& key, const toml::node& n, Range range) const {
        const toml::array* a = n.as_array();
        if (!a || a->size() != 3) fail(key, &n, "must be an array of 3 numbers (got " + (a ? "an array of " + std::to_string(a->size()) : type_name(n)) + ")");
        Vec3 v;
        for (int c = 0; c < 3; ++c) v[c] = checked_number(key, *a->get(static_cast<std::size_t>(c)), range);
        return v;
    }
    static std::string allowed_text(const std::vector<std::string>& allowed) {
        if (allowed.empty()) return "a string";
        std::string s = "one of ";
        for (std::size_t i = 0; i < allowed.size(); ++i) s += (i ? ", \"" : "\"") + allowed[i] + "\"";
        return s;
    }

    const toml::table& table_;
    std::string file_;
    std::string prefix_;
    std::set<std::string> seen_;
};

}  // namespace crushlab
