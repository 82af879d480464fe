#include "io/crack_log.hpp"

#include <charconv>
#include <stdexcept>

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
           "sigma_pa,tau_pa,energy_j,load_force_n,load_displacement_m";
}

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
        put(line, e.tau_pa);
        put(line, e.energy_j);
        put(line, load.force_n);
        put(line, load.displacement_m);
        line.back() = '\n';
        out_ << line;
        ++rows_;
    }
}

}  // namespace crushlab
