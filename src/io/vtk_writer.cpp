#include "io/vtk_writer.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

#include "io/run_directory.hpp"
#include "contact/bonded_model.hpp"
#include "model/ball_store.hpp"
#include "model/wall.hpp"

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

/// An unstructured grid as VTK XML with binary appended data: points, cells, point and cell arrays.
class Grid {
public:
    explicit Grid(const std::vector<Vec3>& points) : points_(points.size()) { point_block_ = app_.add(flatten(points)); }
    template <class T>
    void point_array(const char* type, const std::string& name, int components, const std::vector<T>& v) {
        point_arrays_ += entry(type, name, components, app_.add(v));
    }
    template <class T>
    void cell_array(const char* type, const std::string& name, int components, const std::vector<T>& v) {
        cell_arrays_ += entry(type, name, components, app_.add(v));
    }
    /// Cells of `per_cell` points each (1: VTK_VERTEX, 2: VTK_LINE, 4: VTK_QUAD).
    void cells(const std::vector<std::int64_t>& connectivity, int per_cell) {
        cells_ = connectivity.size() / static_cast<std::size_t>(per_cell);
        std::vector<std::int64_t> offsets(cells_);
        for (std::size_t i = 0; i < cells_; ++i) offsets[i] = static_cast<std::int64_t>((i + 1) * static_cast<std::size_t>(per_cell));
        const std::vector<std::uint8_t> types(cells_, per_cell == 1 ? 1 : per_cell == 2 ? 3 : 9);  // vertex, line, quad
        cell_blocks_ = entry("Int64", "connectivity", 1, app_.add(connectivity)) + entry("Int64", "offsets", 1, app_.add(offsets)) +
                       entry("UInt8", "types", 1, app_.add(types));
    }
    void write(const std::string& path, const char* scalars) const {
        std::ostringstream xml;
        xml << "<?xml version=\"1.0\"?>\n"
            << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
            << "  <UnstructuredGrid>\n"
            << "    <Piece NumberOfPoints=\"" << points_ << "\" NumberOfCells=\"" << cells_ << "\">\n"
            << "      <PointData" << (scalars ? std::string(" Scalars=\"") + scalars + "\"" : "") << ">\n" << point_arrays_
            << "      </PointData>\n      <CellData>\n" << cell_arrays_ << "      </CellData>\n"
            << "      <Points>\n" << entry("Float64", "Points", 3, point_block_) << "      </Points>\n"
            << "      <Cells>\n" << cell_blocks_ << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
            << "  <AppendedData encoding=\"raw\">\n   _";
        std::string content = xml.str();
        content += app_.data();
        content += "\n  </AppendedData>\n</VTKFile>\n";
        write_file_atomic(path, content);
    }

private:
    static std::string entry(const char* type, const std::string& name, int components, std::size_t offset) {
        return std::string("        <DataArray type=\"") + type + "\" Name=\"" + name + "\" NumberOfComponents=\"" +
               std::to_string(components) + "\" format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
    }
    Appended app_;
    std::size_t points_ = 0, cells_ = 0, point_block_ = 0;
    std::string point_arrays_, cell_arrays_, cell_blocks_;
};

std::vector<std::int64_t> iota64(std::size_t n) {
    std::vector<std::int64_t> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::int64_t>(i);
    return v;
}

}  // namespace

void write_balls_vtu(const std::string& path, const BallStore& balls, const std::vector<std::int32_t>* fragment,
                     const std::vector<std::int32_t>* cone_core) {
    const std::size_t n = balls.size();
    std::vector<Vec3> displacement(n);
    for (std::size_t i = 0; i < n; ++i) displacement[i] = balls.position[i] - balls.start_position[i];
    Grid g(balls.position);
    g.point_array("Int64", "id", 1, std::vector<std::int64_t>(balls.id.begin(), balls.id.end()));
    g.point_array("Float64", "radius_m", 1, balls.radius);
    g.point_array("Float64", "velocity_m_per_s", 3, flatten(balls.velocity));
    g.point_array("Float64", "spin_rad_per_s", 3, flatten(balls.spin));
    g.point_array("Float64", "displacement_m", 3, flatten(displacement));
    g.point_array("Float64", "force_n", 3, flatten(balls.force));
    if (fragment) g.point_array("Int32", "fragment_id", 1, *fragment);
    if (cone_core) g.point_array("Int32", "cone_core", 1, *cone_core);
    g.cells(iota64(n), 1);
    g.write(path, "radius_m");
}

void write_joints_vtu(const std::string& path, const BallStore& balls, const BondedPairs& joints) {
    std::vector<std::int64_t> connectivity;
    std::vector<std::int32_t> bonded, state;
    std::vector<double> normal_force;
    const int e = joints.elements;
    for (std::size_t k = 0; k < joints.size(); ++k) {
        if (!joints.active[k]) continue;
        connectivity.push_back(joints.ball1[k]);
        connectivity.push_back(joints.ball2[k]);
        bonded.push_back(joints.bonded_elements[k]);
        state.push_back(joints.bonded_elements[k] == e ? 0 : joints.bonded_elements[k] > 0 ? 1 : 2);
        normal_force.push_back(joints.normal_force_n.empty() ? 0.0 : joints.normal_force_n[k]);
    }
    Grid g(balls.position);
    g.point_array("Int64", "id", 1, std::vector<std::int64_t>(balls.id.begin(), balls.id.end()));
    g.point_array("Float64", "radius_m", 1, balls.radius);
    g.cells(connectivity, 2);
    g.cell_array("Int32", "bonded_elements", 1, bonded);
    g.cell_array("Int32", "state", 1, state);
    g.cell_array("Float64", "normal_force_n", 1, normal_force);
    g.write(path, nullptr);
}

void write_cracks_vtu(const std::string& path, const std::vector<CrackPoint>& cracks) {
    std::vector<Vec3> points, normals;
    std::vector<std::int32_t> mode, stage;
    std::vector<std::int64_t> step;
    std::vector<double> size, force;
    for (const CrackPoint& c : cracks) {
        points.push_back(c.position_m);
        normals.push_back(c.normal);
        mode.push_back(c.shear ? 1 : 0);
        stage.push_back(c.stage);
        step.push_back(static_cast<std::int64_t>(c.step));
        size.push_back(c.size_m);
        force.push_back(c.load_force_n);
    }
    Grid g(points);
    g.point_array("Int32", "mode", 1, mode);
    g.point_array("Int32", "stage", 1, stage);
    g.point_array("Int64", "step", 1, step);
    g.point_array("Float64", "size_m", 1, size);
    g.point_array("Float64", "normal", 3, flatten(normals));
    g.point_array("Float64", "load_force_n", 1, force);
    g.cells(iota64(points.size()), 1);
    g.write(path, "mode");
}

void write_walls_vtu(const std::string& path, const std::vector<Wall>& walls, double size_m) {
    std::vector<Vec3> points;
    std::vector<std::int64_t> connectivity;
    std::vector<double> normal_force, velocity;
    for (const Wall& w : walls) {
        if (w.shape != WallShape::Plane && w.shape != WallShape::Rectangle && w.shape != WallShape::Disk) continue;
        // A square in the plane: the rectangle itself, the disk's bounding square, or size_m across for a plane.
        Vec3 u = w.shape == WallShape::Rectangle ? w.axis_u : cross(w.normal, std::abs(w.normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0});
        u = normalized(u);
        const Vec3 v = cross(w.normal, u);
        const double hu = w.shape == WallShape::Rectangle ? w.half_extent_u_m : w.shape == WallShape::Disk ? w.radius_m : size_m / 2;
        const double hv = w.shape == WallShape::Rectangle ? w.half_extent_v_m : hu;
        for (const auto& [a, b] : {std::pair{-1.0, -1.0}, std::pair{1.0, -1.0}, std::pair{1.0, 1.0}, std::pair{-1.0, 1.0}}) {
            connectivity.push_back(static_cast<std::int64_t>(points.size()));
            points.push_back(w.point_m + u * (a * hu) + v * (b * hv));
        }
        normal_force.push_back(w.normal_force_n());
        for (double c : {w.velocity_m_per_s.x, w.velocity_m_per_s.y, w.velocity_m_per_s.z}) velocity.push_back(c);
    }
    Grid g(points);
    g.cells(connectivity, 4);
    g.cell_array("Float64", "normal_force_n", 1, normal_force);
    g.cell_array("Float64", "velocity_m_per_s", 3, velocity);
    g.write(path, nullptr);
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
