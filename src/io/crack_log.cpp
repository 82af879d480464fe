#include "io/crack_log.hpp"

#include <charconv>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"

namespace crushlab {
namespace {

void put(std::string& line, double v) {
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    line.append(buf, res.ptr);
    line += ',';
}

void put(std::string& line, std::uint64_t v) {
    line += std::to_string(v);
    line += ',';
}

}  // namespace

const char* CrackLogWriter::header() {
    return "step,time_s,joint,ball1_id,ball2_id,element,mode,x_m,y_m,z_m,normal_x,normal_y,normal_z,size_m,"
           "sigma_pa,sigma_bending_pa,tau_pa,energy_j,load_force_n,load_displacement_m";
}

namespace {
/// The header of crack logs written before sigma_bending_pa (read back as well).
constexpr const char* kHeaderWithoutBending =
    "step,time_s,joint,ball1_id,ball2_id,element,mode,x_m,y_m,z_m,normal_x,normal_y,normal_z,size_m,"
    "sigma_pa,tau_pa,energy_j,load_force_n,load_displacement_m";
}  // namespace

CrackLogWriter::CrackLogWriter(const std::string& path, const StreamPosition* resume) {
    if (resume) cut_stream_back(path, *resume);
    out_.open(path, std::ios::binary | (resume ? std::ios::app : std::ios::trunc));
    if (!out_) throw std::runtime_error("cannot write " + path);
    if (resume) rows_ = resume->rows;
    else out_ << header() << '\n';
}

StreamPosition CrackLogWriter::position() {
    out_.flush();
    return {static_cast<std::uint64_t>(out_.tellp()), rows_};
}

void CrackLogWriter::write(const std::vector<CrackEvent>& events, const CrackLoad& load) {
    std::string line;
    for (const CrackEvent& e : events) {
        line.clear();
        put(line, e.step);
        put(line, e.time_s);
        put(line, std::uint64_t{e.joint});
        put(line, e.ball1);
        put(line, e.ball2);
        put(line, std::uint64_t{e.element});
        line += e.mode == CrackMode::Tension ? "tension," : "shear,";
        for (int k = 0; k < 3; ++k) put(line, e.position_m[k]);
        for (int k = 0; k < 3; ++k) put(line, e.normal[k]);
        put(line, e.size_m);
        put(line, e.sigma_pa);
        put(line, e.sigma_bending_pa);
        put(line, e.tau_pa);
        put(line, e.energy_j);
        put(line, load.force_n);
        put(line, load.displacement_m);
        line.back() = '\n';
        out_ << line;
        ++rows_;
    }
}

std::vector<CrackRecord> read_crack_log(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "", "cannot be read (a lab-test run directory has cracks.csv)");
    std::string line;
    if (!std::getline(in, line) || (line != CrackLogWriter::header() && line != kHeaderWithoutBending))
        throw InputError(path, 1, "", "is not a crack log (its header differs from crushlab's cracks.csv)");
    // Logs written before sigma_bending_pa have one column fewer; the load columns are the last two.
    const std::size_t columns = line == CrackLogWriter::header() ? 20 : 19;
    std::vector<CrackRecord> out;
    int number = 1;
    while (std::getline(in, line)) {
        ++number;
        if (line.empty()) continue;
        std::vector<std::string> cell;
        std::stringstream row(line);
        for (std::string c; std::getline(row, c, ',');) cell.push_back(c);
        if (cell.size() != columns)
            throw InputError(path, number, "", "has " + std::to_string(cell.size()) + " cells, not " + std::to_string(columns));
        try {
            CrackRecord r;
            r.step = std::stoull(cell[0]);
            r.ball1 = std::stoull(cell[3]);
            r.ball2 = std::stoull(cell[4]);
            if (cell[6] != "tension" && cell[6] != "shear") throw std::invalid_argument(cell[6]);
            r.shear = cell[6] == "shear";
            r.position_m = {std::stod(cell[7]), std::stod(cell[8]), std::stod(cell[9])};
            r.normal = {std::stod(cell[10]), std::stod(cell[11]), std::stod(cell[12])};
            r.size_m = std::stod(cell[13]);
            r.sigma_pa = std::stod(cell[14]);
            if (columns == 20) r.sigma_bending_pa = std::stod(cell[15]);
            r.load_force_n = std::stod(cell[columns - 2]);
            r.load_displacement_m = std::stod(cell[columns - 1]);
            out.push_back(r);
        } catch (const std::exception&) {
            throw InputError(path, number, "", "has a malformed cell");
        }
    }
    return out;
}

}  // namespace crushlab
