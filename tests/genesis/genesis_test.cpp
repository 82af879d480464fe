// Specimen genesis on small specimens (procedures.md §1): counts, porosity, L/d, the pressure servo,
// release at rest, determinism across threads and seeds, and the .clb file.
#include "genesis/genesis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/binary_archive.hpp"
#include "io/specimen_file.hpp"

namespace crushlab {
namespace {

GenesisSpec small(VesselSpec::Shape shape, std::uint64_t seed = 1) {
    GenesisSpec s;
    s.vessel.shape = shape;
    s.vessel.diameter_m = 0.010;
    s.vessel.height_m = 0.020;
    s.seed = seed;
    s.flat_joint.effective_modulus_pa = 8e9;
    s.flat_joint.stiffness_ratio = 3.0;
    s.flat_joint.friction = 0.577;
    s.flat_joint.bond_tensile_strength_pa = 4e6;
    s.flat_joint.bond_cohesion_pa = 23e6;
    s.flat_joint.bond_friction_angle_deg = 30;
    s.flat_joint.installation_gap_m = 2e-4;
    s.flat_joint.seed = seed;
    return s;
}

/// Balls of a cloud at porosity 0.35 with diameters uniform in [1.0, 1.6] mm: (1 − n)·V / E[πd³/6],
/// E[d³] = (b⁴ − a⁴)/(4(b − a)).
double expected_count(double volume) {
    const double a = 1.0e-3, b = 1.6e-3;
    return 0.65 * volume / (std::numbers::pi / 6.0 * (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a)));
}

class SmallSpecimens : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        set_thread_count(2);
        sphere_ = new Specimen(run_genesis(small(VesselSpec::Shape::Sphere)));
        cylinder_ = new Specimen(run_genesis(small(VesselSpec::Shape::Cylinder)));
    }
    static void TearDownTestSuite() {
        delete sphere_;
        delete cylinder_;
    }
    static Specimen* sphere_;
    static Specimen* cylinder_;
};
Specimen* SmallSpecimens::sphere_ = nullptr;
Specimen* SmallSpecimens::cylinder_ = nullptr;

TEST_F(SmallSpecimens, CountsPorosityAndLOverDFallInTheExpectedRanges) {
    for (const Specimen* s : {sphere_, cylinder_}) {
        const GenesisReport& r = s->report;
        EXPECT_NEAR(static_cast<double>(r.balls), expected_count(s->vessel.volume_m3()), 1.0);
        // Dense random packing is ~0.36; small vessels add the wall layer (~0.42–0.5 in the first diameter).
        EXPECT_GT(r.porosity, 0.33);
        EXPECT_LT(r.porosity, 0.50);
        // Median of U(1.0, 1.6) mm is 1.3 mm: L/d = 10 mm / 1.3 mm = 7.69, give or take the sample median.
        EXPECT_NEAR(r.l_over_d, 10.0 / 1.3, 0.35);
        EXPECT_GT(r.bond_coordination, 4.0);  // g_i = 0.2 mm bonds near neighbours too
        EXPECT_EQ(r.joints, r.joints_bonded);
        EXPECT_NEAR(r.bonded_elements_per_ball, 3.0 * r.bond_coordination / 2.0, 1e-12);
    }
}

TEST_F(SmallSpecimens, RadiusScalingReachesTheMaterialPressureWithinOnePercent) {
    for (const Specimen* s : {sphere_, cylinder_})
        EXPECT_NEAR(s->report.packing_pressure_pa / 1e5, 1.0, 0.01);
}

TEST_F(SmallSpecimens, ReleasedSpecimenIsAtRestStressFreeAndKeepsItsShape) {
    for (const Specimen* s : {sphere_, cylinder_}) {
        const GenesisReport& r = s->report;
        EXPECT_LT(r.unbalanced_ratio, 1e-3);
        EXPECT_LT(std::abs(r.residual_pressure_pa), 1e-3 * 1e5);  // flat joints install stress-free
        EXPECT_EQ(r.escaped, 0u);
        // Ball density from the bulk density: ρ_ball·ΣV_balls = ρ_bulk·V_specimen.
        EXPECT_NEAR(r.ball_density_kg_per_m3 * (1.0 - r.porosity), 2650.0, 1e-9 * 2650.0);
    }
}

TEST_F(SmallSpecimens, SpecimenFileRoundTripsBitExactly) {
    const std::string bytes = specimen_bytes(*cylinder_);
    EXPECT_EQ(specimen_bytes(parse_specimen(bytes, "mem.clb")), bytes);
}

TEST_F(SmallSpecimens, AVersion3FileWithElementNormalForcesIsStillRead) {
    // Version 3 held the elements' normal forces between their shear forces and the joints' forces (the
    // last two arrays, 48 bytes a joint) and, as version 4, no model byte after them (version 5's last
    // byte, 0 for a flat-jointed specimen): build such files from today's bytes (header 24 bytes, checksum 8).
    const std::string bytes = specimen_bytes(*cylinder_);
    const std::size_t joints = cylinder_->joints.size();
    const std::size_t elements = joints * static_cast<std::size_t>(cylinder_->joints.elements_per_joint);
    ASSERT_GT(joints, 100u);
    const std::string payload = bytes.substr(24, bytes.size() - 32);
    ASSERT_EQ(payload.back(), '\0');  // the model byte: flat joint
    const std::string v4_payload = payload.substr(0, payload.size() - 1);
    const std::size_t tail = 48 * joints;
    const std::string normals(8 * elements, '\x7f');  // any values: they are read and dropped
    char magic[8];
    std::copy(bytes.begin(), bytes.begin() + 8, magic);
    const std::string v3 = seal(magic, 3, v4_payload.substr(0, v4_payload.size() - tail) + normals + v4_payload.substr(v4_payload.size() - tail));
    std::uint32_t version = 0;
    const Specimen read = parse_specimen(v3, "v3.clb", &version);
    EXPECT_EQ(version, 3u);
    EXPECT_EQ(read.model, BondedModel::FlatJoint);
    EXPECT_EQ(specimen_bytes(read), bytes);
    const Specimen read4 = parse_specimen(seal(magic, 4, v4_payload), "v4.clb", &version);
    EXPECT_EQ(version, 4u);
    EXPECT_EQ(specimen_bytes(read4), bytes);
}

TEST_F(SmallSpecimens, DamagedSpecimenFilesAreRefusedWithTheReason) {
    const std::string bytes = specimen_bytes(*sphere_);
    auto refused = [&](const std::string& b, const std::string& words) {
        try {
            parse_specimen(b, "bad.clb");
            ADD_FAILURE() << "accepted a damaged file (" << words << ")";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("bad.clb"), std::string::npos);
        }
    };
    refused(bytes.substr(0, bytes.size() / 2), "truncated");
    std::string flipped = bytes;
    flipped[bytes.size() / 3] ^= 0x10;
    refused(flipped, "checksum");
    std::string newer = bytes;
    newer[8] = static_cast<char>(kSpecimenFormatVersion + 1);  // a newer format version
    refused(newer, "version " + std::to_string(kSpecimenFormatVersion + 1));
    refused("not a specimen at all, just text", "magic");
}

TEST(Genesis, SameSeedSameBitsOnOneAndTwoThreadsAndAnotherSeedSamePorosity) {
    auto build = [](int threads, std::uint64_t seed) {
        set_thread_count(threads);
        Specimen s = run_genesis(small(VesselSpec::Shape::Sphere, seed));
        s.report.wall_time_s = 0.0;  // the only field allowed to differ
        return s;
    };
    const Specimen one = build(1, 1), two = build(2, 1), other = build(2, 2);
    EXPECT_EQ(specimen_bytes(one), specimen_bytes(two));
    EXPECT_NE(specimen_bytes(one), specimen_bytes(other));
    EXPECT_NEAR(one.report.porosity, other.report.porosity, 0.01);
}

}  // namespace
}  // namespace crushlab

namespace crushlab {
namespace {

// The balls are packed at the density's value either way, so a grain density of the bulk density's value
// packs and bonds the same balls; only the final density differs, by the specimen's own porosity:
// ρ_ball = ρ_bulk·V/ΣV = ρ_bulk/(1 − n) against the grain value itself.
TEST(Genesis, AGrainDensityPacksTheSameBallsAndGivesThemThatDensity) {
    set_thread_count(2);
    GenesisSpec g = small(VesselSpec::Shape::Sphere);
    g.vessel.diameter_m = 0.007;
    const Specimen bulk = run_genesis(g);
    g.bulk_density_kg_per_m3 = 0.0;
    g.grain_density_kg_per_m3 = 2650.0;
    const Specimen grain = run_genesis(g);
    ASSERT_EQ(grain.balls.size(), bulk.balls.size());
    std::size_t moved = 0;
    for (std::size_t i = 0; i < bulk.balls.size(); ++i) {
        moved += !(grain.balls[i].position_m == bulk.balls[i].position_m && grain.balls[i].radius_m == bulk.balls[i].radius_m);
        EXPECT_EQ(grain.balls[i].density_kg_per_m3, 2650.0);
        EXPECT_NEAR(bulk.balls[i].density_kg_per_m3, 2650.0 / (1.0 - bulk.report.porosity), 1e-9 * 2650.0);
    }
    EXPECT_EQ(moved, 0u);
    EXPECT_EQ(grain.report.joints, bulk.report.joints);
    EXPECT_EQ(grain.report.ball_density_kg_per_m3, 2650.0);
    EXPECT_GT(bulk.report.ball_density_kg_per_m3, 1.4 * 2650.0);  // porosity about 0.35–0.45 at this size
}

// The faceted vessels' geometry against closed forms: 4 segments and 2 bands make the octahedron of
// vertices (±R, 0, 0), (0, ±R, 0), (0, 0, ±R), volume 4R³/3 and surface 4√3·R²; an N-sided prism has the
// cross-section N/2·R²·sin(2π/N); many facets tend to the round shape.
TEST(Genesis, FacetedVesselsHaveThePolyhedraVolumesAndInwardPlanes) {
    const double r = 0.01;
    VesselSpec v;
    v.shape = VesselSpec::Shape::Sphere;
    v.diameter_m = 2.0 * r;
    v.facets = 4;
    EXPECT_NEAR(v.volume_m3(), 4.0 / 3.0 * r * r * r, 1e-15 * r * r * r);
    EXPECT_NEAR(v.surface_area_m2(), 4.0 * std::sqrt(3.0) * r * r, 1e-14 * r * r);
    ASSERT_EQ(v.facet_planes().size(), 8u);
    for (const VesselSpec::Plane& p : v.facet_planes()) {
        // The centre lies inside every face, at the octahedron's inradius R/√3.
        EXPECT_NEAR(dot(Vec3{} - p.point_m, p.normal), r / std::sqrt(3.0), 1e-15);
        EXPECT_NEAR(norm(p.normal), 1.0, 1e-15);
    }
    v.facets = 400;  // the shortfall of an inscribed polyhedron falls as the square of the facets' angle
    EXPECT_NEAR(v.volume_m3() / (4.0 / 3.0 * std::numbers::pi * r * r * r), 1.0, 2e-4);
    EXPECT_NEAR(v.surface_area_m2() / (4.0 * std::numbers::pi * r * r), 1.0, 2e-4);
    v.facets = 12;  // PFC's default: 12 segments, 6 bands, 72 faces
    EXPECT_EQ(v.facet_planes().size(), 72u);

    VesselSpec c;
    c.shape = VesselSpec::Shape::Cylinder;
    c.diameter_m = 2.0 * r;
    c.height_m = 0.03;
    c.facets = 12;
    c.facet_rotation_deg = 15.0;
    EXPECT_NEAR(c.volume_m3(), 3.0 * r * r * 0.03, 1e-17);  // 12/2·R²·sin 30°
    const auto sides = c.facet_planes();
    ASSERT_EQ(sides.size(), 12u);
    // Rotated by half a side, a side faces +x (the last: vertices at 345° and 15°): the plane x = R·cos 15°.
    EXPECT_NEAR(sides[11].normal.x, -1.0, 1e-15);
    EXPECT_NEAR(sides[11].point_m.x, r * std::cos(15.0 * std::numbers::pi / 180.0), 1e-17);
}

// A faceted sphere's balls are packed inside its polyhedron, and the top of the specimen is the pole's vertex:
// the highest ball lies within a ball diameter of the axis.
TEST(Genesis, AFacetedSphereIsPackedInsideItsPolyhedron) {
    set_thread_count(2);
    GenesisSpec g = small(VesselSpec::Shape::Sphere);
    g.vessel.diameter_m = 0.012;
    g.vessel.facets = 6;  // 6 segments, 3 bands: coarse enough to see at this size
    const Specimen s = run_genesis(g);
    ASSERT_GT(s.balls.size(), 100u);
    EXPECT_NEAR(1.0 - s.report.porosity, [&] {
        double solid = 0.0;
        for (const BallSpec& b : s.balls) solid += 4.0 / 3.0 * std::numbers::pi * std::pow(b.radius_m, 3);
        return solid / g.vessel.volume_m3();
    }(), 1e-9);
    const auto planes = g.vessel.facet_planes();
    double worst = 1.0, top = -1.0;
    Vec3 highest;
    for (const BallSpec& b : s.balls) {
        for (const VesselSpec::Plane& p : planes) worst = std::min(worst, (dot(b.position_m - p.point_m, p.normal) - b.radius_m) / b.radius_m);
        if (b.position_m.z + b.radius_m > top) top = b.position_m.z + b.radius_m, highest = b.position_m;
    }
    EXPECT_GT(worst, -0.05);  // inside every facet to the packing's overlaps (released: a few per cent)
    EXPECT_LT(std::hypot(highest.x, highest.y), 1.6e-3);
    EXPECT_EQ(s.vessel.facets, 6);
    // The specimen file keeps the facets (in its report) and round-trips bit-exactly.
    const std::string bytes = specimen_bytes(s);
    const Specimen back = parse_specimen(bytes, "mem.clb");
    EXPECT_EQ(back.vessel.facets, 6);
    EXPECT_EQ(specimen_bytes(back), bytes);
}

TEST(Genesis, ACarvedSphereKeepsTheBallsOfItsBoxWhoseCentresLieInside) {
    // packing = "block": the box round an 8 mm sphere widened on every side by four of the largest balls'
    // diameters (8 + 2·4·1.6 = 20.8 mm edges) is packed as a box specimen of those edges is, and the balls
    // whose centres lie within 4 mm of its centre are kept, in the box's order, and bonded.
    set_thread_count(2);
    GenesisSpec carved = small(VesselSpec::Shape::Sphere);
    carved.vessel.diameter_m = 0.008;
    carved.vessel.carved = true;
    GenesisSpec block = small(VesselSpec::Shape::Box);
    block.vessel.box_size_m = Vec3{1.0, 1.0, 1.0} * (0.008 + 2.0 * 4.0 * 1.6e-3);
    const Specimen c = run_genesis(carved), b = run_genesis(block);
    std::vector<BallSpec> expected;
    for (const BallSpec& ball : b.balls)
        if (norm(ball.position_m) <= 0.004) expected.push_back(ball);
    ASSERT_GT(expected.size(), 100u);
    ASSERT_EQ(c.balls.size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
        EXPECT_EQ(c.balls[k].id, k + 1);
        EXPECT_EQ(c.balls[k].position_m.x, expected[k].position_m.x);
        EXPECT_EQ(c.balls[k].position_m.y, expected[k].position_m.y);
        EXPECT_EQ(c.balls[k].position_m.z, expected[k].position_m.z);
        EXPECT_EQ(c.balls[k].radius_m, expected[k].radius_m);
    }
    // The box's packing pressure, the sphere's porosity and density (ρ_bulk · V_sphere / ΣV_balls).
    EXPECT_EQ(c.report.packing_pressure_pa, b.report.packing_pressure_pa);
    double solid = 0.0;
    for (const BallSpec& ball : expected) solid += 4.0 / 3.0 * std::numbers::pi * std::pow(ball.radius_m, 3);
    const double volume = std::numbers::pi / 6.0 * 0.008 * 0.008 * 0.008;
    EXPECT_NEAR(c.report.porosity, 1.0 - solid / volume, 1e-12);
    EXPECT_NEAR(c.report.ball_density_kg_per_m3, 2650.0 * volume / solid, 1e-9 * c.report.ball_density_kg_per_m3);
    // The specimen file keeps the packing (in its report) and round-trips bit-exactly.
    const std::string bytes = specimen_bytes(c);
    const Specimen back = parse_specimen(bytes, "mem.clb");
    EXPECT_TRUE(back.vessel.carved);
    EXPECT_EQ(specimen_bytes(back), bytes);
}

TEST(Genesis, ImportedPackingIsBondedWithTheSameRuleAndDensity) {
    // Four balls in a row along x, gaps 0, 0.1 mm and 0.3 mm: with g_i = 0.2 mm two joints form.
    GenesisSpec s = small(VesselSpec::Shape::Box);
    s.vessel.box_size_m = {0.02, 0.02, 0.02};
    const double r = 0.5e-3;
    s.imported = {{0.0, 0, 0, r}, {2 * r, 0, 0, r}, {4 * r + 0.1e-3, 0, 0, r}, {6 * r + 0.4e-3, 0, 0, r}};
    set_thread_count(1);
    const Specimen sp = run_genesis(s);
    EXPECT_EQ(sp.report.balls, 4u);
    EXPECT_EQ(sp.report.joints, 2u);
    const double solid = 4 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    EXPECT_NEAR(sp.report.ball_density_kg_per_m3, 2650.0 * 8e-6 / solid, 1e-9 * sp.report.ball_density_kg_per_m3);
}

}  // namespace
}  // namespace crushlab
