#include "io/csv_writer.hpp"

#include <charconv>
#include <filesystem>
#include <stdexcept>

namespace crushlab {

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
    char buf[32];
    for (std::size_t c = 0; c < values.size(); ++c) {
        if (c) line += ',';
        // Shortest representation that reads back to the same double.
        const auto res = std::to_chars(buf, buf + sizeof buf, values[c]);
        line.append(buf, res.ptr);
    }
    line += '\n';
    out_ << line;
    ++rows_;
}

}  // namespace crushlab
