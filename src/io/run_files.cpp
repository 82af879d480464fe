#include "io/run_files.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "io/run_directory.hpp"

namespace crushlab {
namespace fs = std::filesystem;

namespace {

/// A CSV table with a header, numbers only; columns by name.
struct Table {
    std::vector<std::string> names;
    std::vector<std::vector<double>> rows;
    int column(const std::string& path, const std::string& name, bool required = true) const {
        for (std::size_t k = 0; k < names.size(); ++k)
            if (names[k] == name) return static_cast<int>(k);
        if (required) throw InputError(path, 1, name, "column is missing");
        return -1;
    }
};

Table read_table(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "", "cannot be read (is this a complete lab-test run directory? `crushlab run` writes it)");
    Table t;
    std::string line;
    if (!std::getline(in, line)) throw InputError(path, 1, "", "is empty");
    std::stringstream head(line);
    for (std::string c; std::getline(head, c, ',');) t.names.push_back(c);
    int number = 1;
    while (std::getline(in, line)) {
        ++number;
        if (line.empty()) continue;
        std::vector<double> row;
        std::stringstream cells(line);
        for (std::string c; std::getline(cells, c, ',');) {
            char* end = nullptr;
            row.push_back(std::strtod(c.c_str(), &end));
            if (end == c.c_str()) throw InputError(path, number, "", "has a cell that is not a number: '" + c + "'");
        }
        if (row.size() != t.names.size()) throw InputError(path, number, "", "has a row of the wrong length");
        t.rows.push_back(std::move(row));
    }
    return t;
}

}  // namespace

SnapshotState read_snapshot_state(const std::string& dir_name, const std::string& label) {
    const fs::path dir(dir_name);
    const std::string balls_path = (dir / "snapshots" / ("balls_" + label + ".csv")).string();
    const std::string joints_path = (dir / "snapshots" / ("joints_" + label + ".csv")).string();
    const Table b = read_table(balls_path), jt = read_table(joints_path);
    const int c_id = b.column(balls_path, "id"), c_x = b.column(balls_path, "x_m"), c_y = b.column(balls_path, "y_m"),
              c_z = b.column(balls_path, "z_m"), c_r = b.column(balls_path, "radius_m"), c_m = b.column(balls_path, "mass_kg"),
              c_vx = b.column(balls_path, "vx_m_per_s"), c_vy = b.column(balls_path, "vy_m_per_s"),
              c_vz = b.column(balls_path, "vz_m_per_s");
    SnapshotState st;
    for (const auto& r : b.rows) {
        const auto at = [&](int c) { return r[static_cast<std::size_t>(c)]; };
        BallSpec s;
        s.id = static_cast<std::uint64_t>(at(c_id));
        s.position_m = {at(c_x), at(c_y), at(c_z)};
        s.radius_m = at(c_r);
        s.density_kg_per_m3 = at(c_m) / (4.0 / 3.0 * std::numbers::pi * std::pow(s.radius_m, 3));
        s.velocity_m_per_s = {at(c_vx), at(c_vy), at(c_vz)};
        st.index[s.id] = static_cast<std::uint32_t>(st.balls.add(s));
    }
    const int j1 = jt.column(joints_path, "ball1_id"), j2 = jt.column(joints_path, "ball2_id"),
              jb = jt.column(joints_path, "bonded_elements"), je = jt.column(joints_path, "elements"),
              ja = jt.column(joints_path, "active", false);  // older runs list only the active joints
    const auto ball_of = [&](double id, int line) {
        const auto it = st.index.find(static_cast<std::uint64_t>(id));
        if (it == st.index.end()) throw InputError(joints_path, line, "", "names a ball that " + balls_path + " does not hold");
        return it->second;
    };
    for (std::size_t k = 0; k < jt.rows.size(); ++k) {
        const auto& r = jt.rows[k];
        const std::uint32_t a = ball_of(r[static_cast<std::size_t>(j1)], static_cast<int>(k + 2));
        const std::uint32_t c = ball_of(r[static_cast<std::size_t>(j2)], static_cast<int>(k + 2));
        const auto bonded = static_cast<std::uint16_t>(r[static_cast<std::size_t>(jb)]);
        const bool active = ja < 0 || r[static_cast<std::size_t>(ja)] != 0.0;
        st.joints.ball1.push_back(a);
        st.joints.ball2.push_back(c);
        st.joints.active.push_back(active ? 1 : 0);
        st.joints.bonded_elements.push_back(active ? bonded : std::uint16_t{0});
        const bool whole = active && bonded == static_cast<std::uint16_t>(r[static_cast<std::size_t>(je)]);
        st.whole.push_back(whole ? 1 : 0);
        if (whole) st.intact.push_back({a, c});
    }
    return st;
}

void write_crack_history_csv(const std::string& path, const CrackStatistics& s) {
    std::string csv = "step,displacement_m,force_n,cracks_tension,cracks_shear\n";
    char line[200];
    for (const CrackStatistics::Row& r : s.history) {
        std::snprintf(line, sizeof line, "%llu,%.17g,%.17g,%zu,%zu\n", static_cast<unsigned long long>(r.step),
                      r.displacement_m, r.force_n, r.tension, r.shear);
        csv += line;
    }
    write_file_atomic(path, csv);
}

void write_fragments_csv(const std::string& path, const FragmentAnalysis& f) {
    std::string csv = "fragment,balls,mass_kg,centre_x_m,centre_y_m,centre_z_m,extent_x_m,extent_y_m,extent_z_m\n";
    char line[320];
    for (std::size_t k = 0; k < f.fragments.size(); ++k) {
        const Fragment& g = f.fragments[k];
        std::snprintf(line, sizeof line, "%zu,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", k, g.balls, g.mass_kg,
                      g.centre_m.x, g.centre_m.y, g.centre_m.z, g.extent_m.x, g.extent_m.y, g.extent_m.z);
        csv += line;
    }
    write_file_atomic(path, csv);
}

void write_cone_members_csv(const std::string& path, const ConeCore& cone, const SnapshotState& st) {
    std::string csv = "id\n";
    for (std::size_t i = 0; i < cone.member.size(); ++i)
        if (cone.member[i]) csv += std::to_string(st.balls.id[i]) + "\n";
    write_file_atomic(path, csv);
}

}  // namespace crushlab
