#include "io/csv_writer.hpp"

#include <charconv>
#include <filesystem>
#include <stdexcept>

#include "io/run_directory.hpp"
#include "model/ball_store.hpp"

namespace crushlab {

namespace {

void append_number(std::string& line, double v) {
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest form that reads back the same
    line.append(buf, res.ptr);
}

}  // namespace

void write_balls_csv(const std::string& path, const BallStore& b, const std::vector<std::int32_t>* fragment,
                     const std::vector<std::int32_t>* cone_core) {
    std::string text = "id,x_m,y_m,z_m,radius_m,vx_m_per_s,vy_m_per_s,vz_m_per_s,mass_kg";
    if (fragment) text += ",fragment";
    if (cone_core) text += ",cone_core";
    text += '\n';
    for (std::size_t i = 0; i < b.size(); ++i) {
        text += std::to_string(b.id[i]);
        for (double v : {b.position[i].x, b.position[i].y, b.position[i].z, b.radius[i], b.velocity[i].x,
                         b.velocity[i].y, b.velocity[i].z, b.mass[i]}) {
            text += ',';
            append_number(text, v);
        }
        if (fragment) text += ',' + std::to_string((*fragment)[i]);
        if (cone_core) text += ',' + std::to_string((*cone_core)[i]);
        text += '\n';
    }
    write_file_atomic(path, text);
}

void cut_stream_back(const std::string& path, const StreamPosition& at) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec || size < at.bytes)
        throw std::runtime_error(path + " is shorter than at the checkpoint (" + std::to_string(at.bytes) + " bytes)");
    std::filesystem::resize_file(path, at.bytes, ec);
    if (ec) throw std::runtime_error("cannot cut " + path + " back to the checkpoint: " + ec.message());
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns, const StreamPosition* resume)
    : columns_(columns.size()) {
    if (resume) cut_stream_back(path, *resume);
    out_.open(path, std::ios::binary | (resume ? std::ios::app : std::ios::trunc));
    if (!out_) throw std::runtime_error("cannot write " + path);
    if (resume) {
        rows_ = resume->rows;
        return;
    }
    for (std::size_t c = 0; c < columns.size(); ++c) out_ << (c ? "," : "") << columns[c];
    out_ << '\n';
}

StreamPosition CsvWriter::position() {
    out_.flush();
    return {static_cast<std::uint64_t>(out_.tellp()), rows_};
}

void CsvWriter::row(const std::vector<double>& values) {
    if (values.size() != columns_) throw std::logic_error("CSV row has the wrong number of values");
    std::string line;
    for (std::size_t c = 0; c < values.size(); ++c) {
        if (c) line += ',';
        append_number(line, values[c]);
    }
    line += '\n';
    out_ << line;
    ++rows_;
}

}  // namespace crushlab
