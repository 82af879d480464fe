#include "io/specimen_file.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/binary_archive.hpp"
#include "io/run_directory.hpp"

namespace crushlab {

namespace {

constexpr char kMagic[8] = {'C', 'R', 'U', 'S', 'H', 'C', 'L', 'B'};
using Writer = BinaryWriter;
using Reader = BinaryReader;

void put_material(Writer& w, const FlatJointParams& p) {
    w.put(p.effective_modulus_pa); w.put(p.stiffness_ratio); w.put(p.friction);
    w.put(p.bond_tensile_strength_pa); w.put(p.bond_cohesion_pa); w.put(p.bond_friction_angle_deg);
    w.put(p.bond_tensile_strength_std_pa); w.put(p.bond_cohesion_std_pa); w.put(p.radius_multiplier);
    w.put(static_cast<std::int32_t>(p.rings)); w.put(static_cast<std::int32_t>(p.sectors));
    w.put(p.installation_gap_m); w.put(p.bonded_fraction); w.put(p.gapped_fraction);
    w.put(p.gap_mean_m); w.put(p.gap_std_m); w.put(p.deletion_gap_m); w.put(p.seed);
}

FlatJointParams get_material(Reader& r) {
    FlatJointParams p;
    p.effective_modulus_pa = r.get<double>(); p.stiffness_ratio = r.get<double>(); p.friction = r.get<double>();
    p.bond_tensile_strength_pa = r.get<double>(); p.bond_cohesion_pa = r.get<double>(); p.bond_friction_angle_deg = r.get<double>();
    p.bond_tensile_strength_std_pa = r.get<double>(); p.bond_cohesion_std_pa = r.get<double>(); p.radius_multiplier = r.get<double>();
    p.rings = r.get<std::int32_t>(); p.sectors = r.get<std::int32_t>();
    p.installation_gap_m = r.get<double>(); p.bonded_fraction = r.get<double>(); p.gapped_fraction = r.get<double>();
    p.gap_mean_m = r.get<double>(); p.gap_std_m = r.get<double>(); p.deletion_gap_m = r.get<double>(); p.seed = r.get<std::uint64_t>();
    if (p.rings < 1 || p.rings > 8 || p.sectors < 1 || p.sectors > 16) r.fail("its flat-joint element layout is out of range");
    return p;
}

void put_parallel_bond_setup(Writer& w, const ParallelBondSetup& s) {
    const ParallelBondParams& p = s.law;
    for (double v : {p.effective_modulus_pa, p.stiffness_ratio, p.friction, p.bond_effective_modulus_pa, p.bond_stiffness_ratio,
                     p.bond_tensile_strength_pa, p.bond_tensile_strength_std_pa, p.bond_cohesion_pa, p.bond_cohesion_std_pa,
                     p.bond_friction_angle_deg, p.radius_multiplier, p.moment_contribution, s.installation_gap_m})
        w.put(v);
    w.put(s.seed);
}

ParallelBondSetup get_parallel_bond_setup(Reader& r) {
    ParallelBondSetup s;
    ParallelBondParams& p = s.law;
    for (double* v : {&p.effective_modulus_pa, &p.stiffness_ratio, &p.friction, &p.bond_effective_modulus_pa, &p.bond_stiffness_ratio,
                      &p.bond_tensile_strength_pa, &p.bond_tensile_strength_std_pa, &p.bond_cohesion_pa, &p.bond_cohesion_std_pa,
                      &p.bond_friction_angle_deg, &p.radius_multiplier, &p.moment_contribution, &s.installation_gap_m})
        *v = r.get<double>();
    s.seed = r.get<std::uint64_t>();
    if (!(p.effective_modulus_pa > 0.0) || !(p.bond_effective_modulus_pa > 0.0) || !(p.radius_multiplier > 0.0))
        r.fail("its parallel-bond material has a modulus or radius multiplier that is not > 0");
    return s;
}

}  // namespace

nlohmann::json report_json(const Specimen& s) {
    const GenesisReport& r = s.report;
    const char* shape = s.vessel.shape == VesselSpec::Shape::Box ? "box"
                        : s.vessel.shape == VesselSpec::Shape::Cylinder ? "cylinder" : "sphere";
    nlohmann::json j;
    j["balls"] = r.balls;
    j["bonded_model"] = bonded_model_table(s.model);
    j["joints"] = r.joints;  // the parallel bonds of a parallel-bonded specimen
    j["porosity"] = r.porosity;
    j["l_over_d"] = r.l_over_d;
    j["seed"] = r.seed;
    j["vessel"] = {{"shape", shape}, {"diameter_m", s.vessel.diameter_m}, {"height_m", s.vessel.height_m},
                   {"box_size_m", {s.vessel.box_size_m.x, s.vessel.box_size_m.y, s.vessel.box_size_m.z}}};
    if (s.vessel.facets > 0) {
        j["vessel"]["facets"] = s.vessel.facets;
        j["vessel"]["facet_rotation_deg"] = s.vessel.facet_rotation_deg;
    }
    if (s.vessel.carved) j["vessel"]["packing"] = "block";
    j["median_diameter_m"] = r.median_diameter_m;
    j["coordination"] = r.coordination;
    j["bond_coordination"] = r.bond_coordination;
    j["bonded_elements_per_ball"] = r.bonded_elements_per_ball;
    j["joints_by_type"] = {{"bonded", r.joints_bonded}, {"gapped", r.joints_gapped}, {"slit", r.joints_slit}};
    j["packing_pressure_pa"] = r.packing_pressure_pa;
    j["residual_pressure_pa"] = r.residual_pressure_pa;
    j["radius_scale"] = r.radius_scale;
    j["interior_porosity"] = r.interior_porosity;
    j["shell_porosity"] = r.shell_porosity;
    j["layer_porosity"] = r.layer_porosity;
    j["fabric_anisotropy"] = r.fabric_anisotropy;
    j["balls_with_fewer_than_3_contacts"] = r.floaters;
    j["balls_outside_vessel"] = r.escaped;
    j["ball_density_kg_per_m3"] = r.ball_density_kg_per_m3;
    j["kinetic_energy_j"] = r.kinetic_energy_j;
    j["unbalanced_ratio"] = r.unbalanced_ratio;
    j["steps"] = r.steps;
    j["wall_time_s"] = r.wall_time_s;
    return j;
}

std::string specimen_bytes(const Specimen& s) {
    Writer w;
    const JointTable& t = s.joints;
    w.put(static_cast<std::uint64_t>(s.balls.size()));
    w.put(static_cast<std::uint64_t>(t.size()));
    // (an empty table, as a parallel-bonded specimen's, has the layout's count)
    w.put(static_cast<std::int32_t>(t.size() ? t.elements_per_joint : s.material.rings * s.material.sectors));
    put_material(w, s.material);
    w.put(static_cast<std::uint32_t>(s.vessel.shape));
    w.put(s.vessel.box_size_m); w.put(s.vessel.diameter_m); w.put(s.vessel.height_m);
    w.put_string(report_json(s).dump());
    // The report's numbers bit-exactly (the JSON is for people and other tools).
    const GenesisReport& r = s.report;
    for (double v : {r.porosity, r.l_over_d, r.median_diameter_m, r.coordination, r.bond_coordination,
                     r.bonded_elements_per_ball, r.packing_pressure_pa, r.residual_pressure_pa, r.radius_scale,
                     r.interior_porosity, r.fabric_anisotropy, r.ball_density_kg_per_m3, r.kinetic_energy_j,
                     r.unbalanced_ratio, r.wall_time_s})
        w.put(v);
    for (std::uint64_t v : {std::uint64_t{r.balls}, std::uint64_t{r.joints}, std::uint64_t{r.joints_bonded},
                            std::uint64_t{r.joints_gapped}, std::uint64_t{r.joints_slit}, std::uint64_t{r.floaters},
                            std::uint64_t{r.escaped}, r.steps, r.seed})
        w.put(v);
    w.put(static_cast<std::uint64_t>(r.shell_porosity.size())); w.put_all(r.shell_porosity);
    w.put(static_cast<std::uint64_t>(r.layer_porosity.size())); w.put_all(r.layer_porosity);
    for (const BallSpec& b : s.balls) {
        w.put(b.id); w.put(b.position_m); w.put(b.radius_m); w.put(b.density_kg_per_m3);
    }
    w.put_all(t.ball1); w.put_all(t.ball2); w.put_all(t.type); w.put_all(t.active); w.put_all(t.radius_m);
    w.put_all(t.normal_stiffness); w.put_all(t.initial_gap_m); w.put_all(t.surface_gap_m); w.put_all(t.bend_rad);
    w.put_all(t.shear_displacement_m); w.put_all(t.axis1); w.put_all(t.normal); w.put_all(t.tensile_strength_pa);
    w.put_all(t.cohesion_pa); w.put_all(t.tan_friction_angle); w.put_all(t.bonded_elements);
    w.put_all(t.element_state); w.put_all(t.element_shear_n);
    w.put_all(t.force); w.put_all(t.moment2);
    // Version 5: the model, and a parallel-bonded specimen's material and bonds (its joint table is empty).
    w.put(static_cast<std::uint8_t>(s.model));
    if (s.model == BondedModel::ParallelBond) {
        put_parallel_bond_setup(w, s.parallel_bond);
        w.put(static_cast<std::uint64_t>(s.bonds.size()));
        w.put_all(s.bonds.ball1); w.put_all(s.bonds.ball2); w.put_all(s.bonds.bond);
    }

    return seal(kMagic, kSpecimenFormatVersion, w.bytes);
}

void write_specimen(const std::string& path, const Specimen& s) { write_file_atomic(path, specimen_bytes(s)); }

Specimen parse_specimen(const std::string& bytes, const std::string& path, std::uint32_t* version_out) {
    std::uint32_t version = 0;
    Reader r = open_sealed(bytes, kMagic, 1, kSpecimenFormatVersion, path, "is not a valid specimen file", version);
    if (version_out != nullptr) *version_out = version;
    Specimen s;
    const auto balls = r.get<std::uint64_t>();
    const auto joints = r.get<std::uint64_t>();
    const auto per_joint = r.get<std::int32_t>();
    s.material = get_material(r);
    // Counts are checked against the bytes left before anything is allocated for them.
    if (s.material.rings < 1 || s.material.rings > 64 || s.material.sectors < 1 || s.material.sectors > 64)
        r.fail("its element layout (rings, sectors) is out of range [1, 64]");
    if (per_joint != s.material.rings * s.material.sectors) r.fail("its element count does not match its layout");
    r.expect_count(balls, 48, "balls");
    r.expect_count(joints, 196 + (version <= 3 ? 25 : 17) * static_cast<std::size_t>(per_joint), "joints");
    const auto shape = r.get<std::uint32_t>();
    if (shape > 2) r.fail("its vessel shape is unknown");
    s.vessel.shape = static_cast<VesselSpec::Shape>(shape);
    s.vessel.box_size_m = r.vec3(); s.vessel.diameter_m = r.get<double>(); s.vessel.height_m = r.get<double>();
    // The JSON copy of the report; a faceted vessel's facets are kept there only.
    if (const nlohmann::json report = nlohmann::json::parse(r.string(), nullptr, false);
        report.is_object() && report.contains("vessel") && report["vessel"].is_object()) {
        const nlohmann::json& v = report["vessel"];
        if (v.contains("facets") && v["facets"].is_number_integer()) {
            const auto facets = v["facets"].get<std::int64_t>();
            if (facets >= 0 && facets <= VesselSpec::kMaxFacets) s.vessel.facets = static_cast<int>(facets);
        }
        if (v.contains("facet_rotation_deg") && v["facet_rotation_deg"].is_number())
            s.vessel.facet_rotation_deg = v["facet_rotation_deg"].get<double>();
        s.vessel.carved = v.contains("packing") && v["packing"] == "block";
    }
    GenesisReport& rep = s.report;
    for (double* v : {&rep.porosity, &rep.l_over_d, &rep.median_diameter_m, &rep.coordination, &rep.bond_coordination,
                      &rep.bonded_elements_per_ball, &rep.packing_pressure_pa, &rep.residual_pressure_pa, &rep.radius_scale,
                      &rep.interior_porosity, &rep.fabric_anisotropy, &rep.ball_density_kg_per_m3, &rep.kinetic_energy_j,
                      &rep.unbalanced_ratio, &rep.wall_time_s})
        *v = r.get<double>();
    std::uint64_t u[9];
    for (std::uint64_t& v : u) v = r.get<std::uint64_t>();
    rep.balls = u[0]; rep.joints = u[1]; rep.joints_bonded = u[2]; rep.joints_gapped = u[3]; rep.joints_slit = u[4];
    rep.floaters = u[5]; rep.escaped = u[6]; rep.steps = u[7]; rep.seed = u[8];
    r.get_all(rep.shell_porosity, r.get<std::uint64_t>() & 0xff);
    r.get_all(rep.layer_porosity, r.get<std::uint64_t>() & 0xff);
    s.balls.resize(balls);
    for (BallSpec& b : s.balls) {
        b.id = r.get<std::uint64_t>(); b.position_m = r.vec3(); b.radius_m = r.get<double>(); b.density_kg_per_m3 = r.get<double>();
        if (!(b.radius_m > 0.0) || !(b.density_kg_per_m3 > 0.0)) r.fail("ball " + std::to_string(b.id) + " has a non-positive radius or density");
    }
    JointTable& t = s.joints;
    t.elements_per_joint = per_joint;
    t.unit_elements = flat_joint_elements(1.0, s.material.rings, s.material.sectors);
    const std::size_t e = joints * static_cast<std::size_t>(per_joint);
    r.get_all(t.ball1, joints); r.get_all(t.ball2, joints); r.get_all(t.type, joints); r.get_all(t.active, joints);
    r.get_all(t.radius_m, joints); r.get_all(t.normal_stiffness, joints); r.get_all(t.initial_gap_m, joints);
    // Version 1 held the in-plane state as global vectors: read them, then take their frame components.
    std::vector<Vec3> bend_v1, slide_v1, shear_v1;
    r.get_all(t.surface_gap_m, joints);
    if (version == 1) r.get_all(bend_v1, joints), r.get_all(slide_v1, joints);
    else r.get_all(t.bend_rad, joints), r.get_all(t.shear_displacement_m, joints);
    r.get_all(t.axis1, joints); r.get_all(t.normal, joints); r.get_all(t.tensile_strength_pa, joints);
    r.get_all(t.cohesion_pa, joints); r.get_all(t.tan_friction_angle, joints); r.get_all(t.bonded_elements, joints);
    r.get_all(t.element_state, e);
    if (version == 1) r.get_all(shear_v1, e);
    else r.get_all(t.element_shear_n, e);
    // Versions 1 to 3 also held the elements' normal forces, 1 and 2 their moments and the moment on
    // ball1: they follow from the rest.
    std::vector<double> normals_v3, moments_v2;
    if (version <= 3) r.get_all(normals_v3, e);
    std::vector<Vec3> moment1_v2;
    if (version <= 2) r.get_all(moments_v2, e), r.get_all(moments_v2, e);
    r.get_all(t.force, joints);
    if (version <= 2) r.get_all(moment1_v2, joints);
    r.get_all(t.moment2, joints);
    if (version == 1) {
        t.bend_rad.resize(joints);
        t.shear_displacement_m.resize(joints);
        t.element_shear_n.resize(e);
        for (std::size_t k = 0; k < joints; ++k) {
            const Vec3 t1 = t.axis1[k], t2 = cross(t.normal[k], t1);
            auto on_frame = [&](const Vec3& v) { return Vec2{dot(v, t1), dot(v, t2)}; };
            t.bend_rad[k] = on_frame(bend_v1[k]);
            t.shear_displacement_m[k] = on_frame(slide_v1[k]);
            for (int el = 0; el < per_joint; ++el) t.element_shear_n[t.element(k, el)] = on_frame(shear_v1[t.element(k, el)]);
        }
    }
    for (std::size_t k = 0; k < joints; ++k)
        if (t.ball1[k] >= balls || t.ball2[k] >= balls) r.fail("joint " + std::to_string(k) + " names a ball that is not in the file");
    if (version >= 5) {
        const auto model = r.get<std::uint8_t>();
        if (model > 1) r.fail("its bonded model is unknown");
        s.model = static_cast<BondedModel>(model);
    }
    if (s.model == BondedModel::ParallelBond) {
        if (joints != 0) r.fail("a parallel-bonded specimen holds flat joints");
        s.parallel_bond = get_parallel_bond_setup(r);
        const auto n = r.get<std::uint64_t>();
        r.expect_count(n, 8 + sizeof(ParallelBond), "parallel bonds");
        ParallelBondTable& b = s.bonds;
        r.get_all(b.ball1, n); r.get_all(b.ball2, n); r.get_all(b.bond, n);
        b.force.assign(n, {});
        b.moment2.assign(n, {});
        for (std::size_t k = 0; k < n; ++k) {
            if (b.ball1[k] >= balls || b.ball2[k] >= balls) r.fail("parallel bond " + std::to_string(k) + " names a ball that is not in the file");
            if (static_cast<std::uint8_t>(b.bond[k].status) > 2) r.fail("parallel bond " + std::to_string(k) + " has an unknown status");
        }
    }
    if (!r.done()) r.fail("it has data after its last section");
    return s;
}

Specimen read_specimen(const std::string& path, std::uint32_t* version) { return parse_specimen(read_file(path), path, version); }

}  // namespace crushlab
