#pragma once
/// \file A streamed CSV table: header once, rows appended with full double precision.
#include <fstream>
#include <string>
#include <vector>

namespace crushlab {

class CsvWriter {
public:
    /// Opens path for writing and writes the header (column names carry their units).
    CsvWriter(const std::string& path, const std::vector<std::string>& columns);
    /// Appends one row; values.size() must equal the number of columns.
    void row(const std::vector<double>& values);
    void flush() { out_.flush(); }
    std::size_t rows() const { return rows_; }

private:
    std::ofstream out_;
    std::size_t columns_ = 0;
    std::size_t rows_ = 0;
};

}  // namespace crushlab
