#include "io/calibration_files.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/run_directory.hpp"

namespace crushlab {
namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cell += '"', ++i;
            else if (c == '"') quoted = false;
            else cell += c;
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            out.push_back(cell);
            cell.clear();
        } else if (c != '\r') {
            cell += c;
        }
    }
    out.push_back(cell);
    return out;
}

std::string csv_cell(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q;
    q.push_back('"');
    for (char c : s) {
        if (c == '"') q.push_back('"');
        q.push_back(c == '\n' ? ' ' : c);
    }
    q.push_back('"');
    return q;
}

std::string number(double v) {
    if (std::isnan(v)) return "";
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

std::string num(double v) {
    if (std::isnan(v)) return "";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

RunsTable parse_runs_csv(const std::string& text, const std::string& path) {
    std::istringstream in(text);
    std::string line;
    int line_no = 0;
    std::vector<std::string> header;
    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line != "\r") break;
    }
    header = split_csv_line(line);
    if (header.size() < 2 || header[0].empty()) throw InputError(path, line_no, "", "has no header line (run, seed, status, ...)");
    const auto column = [&](const std::string& name) -> int {
        const auto it = std::find(header.begin(), header.end(), name);
        return it == header.end() ? -1 : static_cast<int>(it - header.begin());
    };
    const int c_run = column("run"), c_seed = column("seed"), c_status = column("status"), c_wall = column("wall_seconds");
    if (c_run < 0) throw InputError(path, line_no, "run", "column is missing (the header needs run, seed, status, the factors and the responses)");
    RunsTable t;
    std::vector<int> c_value, c_level, c_response;
    for (std::size_t i = 0; i < header.size(); ++i) {
        const std::string& h = header[i];
        if (static_cast<int>(i) == c_run || static_cast<int>(i) == c_seed || static_cast<int>(i) == c_status ||
            static_cast<int>(i) == c_wall)
            continue;
        if (h.size() > 6 && h.compare(h.size() - 6, 6, "_level") == 0) {
            const int v = column(h.substr(0, h.size() - 6));
            if (v < 0) throw InputError(path, line_no, h, "column has no value column " + h.substr(0, h.size() - 6) + " beside it");
            continue;
        }
        if (column(h + "_level") >= 0) {
            t.factors.push_back(h);
            c_value.push_back(static_cast<int>(i));
            c_level.push_back(column(h + "_level"));
        } else {
            if (h.empty()) throw InputError(path, line_no, "", "has an empty column name (column " + std::to_string(i + 1) + ")");
            t.responses.push_back(h);
            c_response.push_back(static_cast<int>(i));
        }
    }
    if (t.factors.empty()) throw InputError(path, line_no, "", "has no factor columns (a factor is a column <key> with a <key>_level column)");
    const auto parse_number = [&](const std::string& cell, const std::string& key, bool allow_empty) {
        if (cell.empty()) {
            if (allow_empty) return std::numeric_limits<double>::quiet_NaN();
            throw InputError(path, line_no, key, "is empty");
        }
        char* end = nullptr;
        const double v = std::strtod(cell.c_str(), &end);
        if (end == cell.c_str() || *end != '\0') throw InputError(path, line_no, key, "is not a number: '" + cell + "'");
        return v;
    };
    while (std::getline(in, line)) {
        ++line_no;
        if (line.empty() || line == "\r") continue;
        const auto cells = split_csv_line(line);
        if (cells.size() != header.size())
            throw InputError(path, line_no, "", "has " + std::to_string(cells.size()) + " cells, the header " +
                                                    std::to_string(header.size()));
        RunsRow r;
        const double run = parse_number(cells[static_cast<std::size_t>(c_run)], "run", false);
        if (run < 1 || run != std::floor(run) || run > 1e6) throw InputError(path, line_no, "run", "must be a whole number >= 1");
        r.run = static_cast<int>(run);
        if (c_seed >= 0) {
            const double s = parse_number(cells[static_cast<std::size_t>(c_seed)], "seed", false);
            if (s < 0 || s != std::floor(s) || s > 1.8e19) throw InputError(path, line_no, "seed", "must be a whole number >= 0");
            r.seed = static_cast<std::uint64_t>(s);
        }
        r.status = c_status >= 0 ? cells[static_cast<std::size_t>(c_status)] : "complete";
        for (std::size_t j = 0; j < t.factors.size(); ++j) {
            r.factor_value.push_back(parse_number(cells[static_cast<std::size_t>(c_value[j])], t.factors[j], false));
            const double l = parse_number(cells[static_cast<std::size_t>(c_level[j])], t.factors[j] + "_level", false);
            if (l < 1 || l != std::floor(l) || l > 100)
                throw InputError(path, line_no, t.factors[j] + "_level", "must be a level index 1, 2, 3, ...");
            r.factor_level.push_back(static_cast<int>(l));
        }
        for (std::size_t j = 0; j < t.responses.size(); ++j)
            r.response.push_back(parse_number(cells[static_cast<std::size_t>(c_response[j])], t.responses[j], true));
        if (c_wall >= 0) {
            const double w = parse_number(cells[static_cast<std::size_t>(c_wall)], "wall_seconds", true);
            r.wall_seconds = std::isnan(w) ? 0.0 : w;
        }
        t.rows.push_back(std::move(r));
    }
    return t;
}

RunsTable read_runs_csv(const std::string& path) { return parse_runs_csv(read_file(path), path); }

std::string runs_csv_text(const RunsTable& t) {
    std::string s = "run,seed,status";
    for (const auto& f : t.factors) s += "," + f + "," + f + "_level";
    for (const auto& r : t.responses) s += "," + r;
    s += ",wall_seconds\n";
    for (const auto& r : t.rows) {
        s += std::to_string(r.run) + "," + std::to_string(r.seed) + "," + csv_cell(r.status);
        for (std::size_t j = 0; j < t.factors.size(); ++j) {
            s += ',';
            s += number(r.factor_value[j]);
            s += ',';
            s += std::to_string(r.factor_level[j]);
        }
        for (std::size_t j = 0; j < t.responses.size(); ++j) {
            s += ',';
            s += number(j < r.response.size() ? r.response[j] : std::numeric_limits<double>::quiet_NaN());
        }
        char w[32];
        std::snprintf(w, sizeof w, "%.1f", r.wall_seconds);
        s += std::string(",") + w + "\n";
    }
    return s;
}

void write_anova_outputs(const RunsAnova& a, const RunsTable& t, const std::string& dir) {
    namespace fs = std::filesystem;
    fs::create_directories(dir);
    std::string all = "# ANOVA of the calibration runs\n\n" + std::to_string(a.runs) + " runs × " + std::to_string(a.seeds) +
                      " seed(s); factors: ";
    for (std::size_t j = 0; j < t.factors.size(); ++j) all += (j ? ", " : "") + t.factors[j];
    all += ".\n\n";
    nlohmann::json j;
    j["runs"] = a.runs;
    j["seeds"] = a.seeds;
    j["factors"] = t.factors;
    // The value of each level of each factor (from the first row that has it).
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t f = 0; f < t.factors.size(); ++f) {
        std::map<int, double> v;
        for (const auto& r : t.rows) v.emplace(r.factor_level[f], r.factor_value[f]);
        nlohmann::json list = nlohmann::json::array();
        for (auto [level, value] : v) list.push_back(value);
        values[t.factors[f]] = list;
    }
    j["level_values"] = values;
    j["skipped"] = a.skipped;
    j["responses"] = nlohmann::json::array();
    for (std::size_t k = 0; k < a.tables.size(); ++k) {
        const AnovaTable& tab = a.tables[k];
        std::string csv = "factor,ss,df,ms,f,p,contribution,range,significant\n";
        for (const AnovaRow& r : tab.factors)
            csv += r.factor + "," + num(r.ss) + "," + num(r.df) + "," + num(r.ms) + "," + num(r.f) + "," + num(r.p) + "," +
                   num(r.contribution) + "," + num(r.range) + "," + (r.significant ? "true" : "false") + "\n";
        csv += "error," + num(tab.error.ss) + "," + num(tab.error.df) + "," + num(tab.error.ms) + ",,," +
               num(tab.error.contribution) + ",,\n";
        write_file_atomic((fs::path(dir) / ("anova_" + tab.response + ".csv")).string(), csv);
        std::string md = anova_markdown(tab);
        char cov[160] = "";
        if (std::isfinite(a.seed_cov_mean[k]))
            std::snprintf(cov, sizeof cov, "\nSeed-to-seed coefficient of variation: mean %.2f %%, largest %.2f %% (over %zu runs, %zu seeds).\n",
                          100 * a.seed_cov_mean[k], 100 * a.seed_cov_max[k], a.runs, a.seeds);
        md += cov;
        write_file_atomic((fs::path(dir) / ("anova_" + tab.response + ".md")).string(), md);
        all += md + "\n";
        nlohmann::json r;
        r["response"] = tab.response;
        r["grand_mean"] = tab.grand_mean;
        r["alpha"] = tab.alpha;
        r["f_critical"] = finite_or_null(tab.f_critical);
        r["seed_cov_mean"] = finite_or_null(a.seed_cov_mean[k]);
        r["seed_cov_max"] = finite_or_null(a.seed_cov_max[k]);
        r["error"] = {{"ss", tab.error.ss}, {"df", tab.error.df}, {"ms", finite_or_null(tab.error.ms)}};
        r["factors"] = nlohmann::json::array();
        for (const AnovaRow& f : tab.factors)
            r["factors"].push_back({{"factor", f.factor}, {"ss", f.ss}, {"df", f.df}, {"ms", f.ms}, {"f", finite_or_null(f.f)},
                                    {"p", finite_or_null(f.p)}, {"contribution", f.contribution}, {"range", f.range},
                                    {"significant", f.significant}, {"level_means", f.level_means}});
        j["responses"].push_back(r);
    }
    for (const auto& s : a.skipped) all += "Not analysed: " + s + " (no measured value).\n";
    write_file_atomic((fs::path(dir) / "anova.md").string(), all);
    write_file_atomic((fs::path(dir) / "anova.json").string(), j.dump(2) + "\n");
}

}  // namespace crushlab
