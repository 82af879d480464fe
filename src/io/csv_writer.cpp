#include "io/csv_writer.hpp"

#include <charconv>
#include <stdexcept>

namespace crushlab {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns)
    : out_(path, std::ios::binary | std::ios::trunc), columns_(columns.size()) {
    if (!out_) throw std::runtime_error("cannot write " + path);
    for (std::size_t c = 0; c < columns.size(); ++c) out_ << (c ? "," : "") << columns[c];
    out_ << '\n';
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
