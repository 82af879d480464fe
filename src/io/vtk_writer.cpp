#include "io/vtk_writer.hpp"

#include <cstdint>
#include <cstring>
#include <sstream>

#include "io/run_directory.hpp"
#include "model/ball_store.hpp"

namespace crushlab {
namespace {

/// Collects the appended binary block: each array is a UInt64 byte count followed by the raw bytes.
class Appended {
public:
    template <class T>
    std::size_t add(const std::vector<T>& values) {
        const std::size_t offset = data_.size();
        const std::uint64_t bytes = values.size() * sizeof(T);
        append(&bytes, sizeof bytes);
        append(values.data(), bytes);
        return offset;
    }
    const std::string& data() const { return data_; }

private:
    void append(const void* p, std::size_t n) { data_.append(static_cast<const char*>(p), n); }
    std::string data_;
};

std::vector<double> flatten(const std::vector<Vec3>& v) {
    std::vector<double> out(3 * v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        out[3 * i] = v[i].x;
        out[3 * i + 1] = v[i].y;
        out[3 * i + 2] = v[i].z;
    }
    return out;
}

}  // namespace

void write_balls_vtu(const std::string& path, const BallStore& balls, const std::vector<std::int32_t>* fragment) {
    const std::size_t n = balls.size();
    Appended app;
    std::ostringstream xml;
    std::vector<Vec3> displacement(n);
    for (std::size_t i = 0; i < n; ++i) displacement[i] = balls.position[i] - balls.start_position[i];
    std::vector<std::int64_t> ids(balls.id.begin(), balls.id.end());
    std::vector<std::int64_t> connectivity(n), offsets(n);
    for (std::size_t i = 0; i < n; ++i) {
        connectivity[i] = static_cast<std::int64_t>(i);
        offsets[i] = static_cast<std::int64_t>(i + 1);
    }
    const std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX

    auto array = [&](const char* type, const char* name, int components, std::size_t offset) {
        xml << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\""
            << components << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
    };
    xml << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "  <UnstructuredGrid>\n"
        << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
        << "      <PointData Scalars=\"radius_m\" Vectors=\"velocity_m_per_s\">\n";
    array("Int64", "id", 1, app.add(ids));
    array("Float64", "radius_m", 1, app.add(balls.radius));
    array("Float64", "velocity_m_per_s", 3, app.add(flatten(balls.velocity)));
    array("Float64", "spin_rad_per_s", 3, app.add(flatten(balls.spin)));
    array("Float64", "displacement_m", 3, app.add(flatten(displacement)));
    array("Float64", "force_n", 3, app.add(flatten(balls.force)));
    if (fragment) array("Int32", "fragment_id", 1, app.add(*fragment));
    xml << "      </PointData>\n      <Points>\n";
    array("Float64", "Points", 3, app.add(flatten(balls.position)));
    xml << "      </Points>\n      <Cells>\n";
    array("Int64", "connectivity", 1, app.add(connectivity));
    array("Int64", "offsets", 1, app.add(offsets));
    array("UInt8", "types", 1, app.add(types));
    xml << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
        << "  <AppendedData encoding=\"raw\">\n   _";
    std::string content = xml.str();
    content += app.data();
    content += "\n  </AppendedData>\n</VTKFile>\n";
    write_file_atomic(path, content);
}

void PvdSeries::add(double time_s, const std::string& file) {
    entries_.emplace_back(time_s, file);
    std::ostringstream xml;
    xml.precision(17);
    xml << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "  <Collection>\n";
    for (const auto& [t, f] : entries_)
        xml << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
    xml << "  </Collection>\n</VTKFile>\n";
    write_file_atomic(path_, xml.str());
}

}  // namespace crushlab
