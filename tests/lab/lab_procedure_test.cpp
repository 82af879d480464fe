// The lab-test harnesses on small bonded specimens: a UCS cylinder reaches a peak and stops by the
// post-peak rule; a Brazilian disk has most of its cracks at the peak in the band along the loaded diameter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>

#include "core/parallel.hpp"
#include "lab/lab_procedure.hpp"
#include "support/paper_material.hpp"

namespace crushlab {
namespace {

/// The paper's gypsum (Table 3) on a small cylinder of diameter d and height h.
Specimen small_cylinder(double d, double h) {
    GenesisSpec g;
    g.vessel.shape = VesselSpec::Shape::Cylinder;
    g.vessel.diameter_m = d;
    g.vessel.height_m = h;
    g.ball_diameter_min_m = 1.0e-3;
    g.ball_diameter_max_m = 1.6e-3;
    g.bulk_density_kg_per_m3 = 2650;
    g.flat_joint = test::paper_flat_joint();
    return run_genesis(g);
}

void run_to_end(Simulation& sim, LabTest& test) {
    test.setup(sim);
    for (int guard = 0; !test.done() && guard < 2'000'000; ++guard) test.step(sim);
}

Simulation loaded(const Specimen& s) {
    SimulationSettings st;
    st.damping = 0.7;
    st.linear = {s.material.effective_modulus_pa, s.material.stiffness_ratio, s.material.friction};
    Simulation sim(st);
    for (const BallSpec& b : s.balls) sim.balls().add(b);
    sim.adopt_flat_joints(s.joints, s.material);
    return sim;
}

LabTestSpec ucs_spec() {
    LabTestSpec spec;
    spec.kind = LabTestKind::Ucs;
    return spec;
}

/// A UCS test set up on the small cylinder, for stepping by hand.
struct SmallUcs {
    Specimen specimen;
    Simulation sim;
    LabTest test;
    explicit SmallUcs(double diameter_m = 0.008, double height_m = 0.016)
        : specimen(small_cylinder(diameter_m, height_m)), sim(loaded(specimen)), test(ucs_spec(), specimen.vessel) {
        set_thread_count(1);
        test.setup(sim);
    }
};

TEST(LabTest, SmallUcsCylinderPeaksAndStopsPastThePeak) {
    set_thread_count(2);
    const Specimen s = small_cylinder(0.008, 0.016);
    Simulation sim = loaded(s);
    EXPECT_EQ(sim.joint_counts().installed, s.joints.size());
    LabTestSpec spec;
    spec.kind = LabTestKind::Ucs;
    LabTest test(spec, s.vessel);
    run_to_end(sim, test);
    ASSERT_TRUE(test.done());
    EXPECT_EQ(test.stop_reason(), "post_peak");
    double ucs = 0, e = 0, strain_at_peak = 0;
    for (const auto& [k, v] : test.results()) {
        if (k == "ucs_pa") ucs = v;
        if (k == "young_modulus_pa") e = v;
        if (k == "axial_strain_at_peak") strain_at_peak = v;
    }
    // The last sample is below 0.8 of the peak, which came before it.
    const std::vector<double>& last = test.sample();
    EXPECT_LT(last[5], 0.8 * ucs);
    EXPECT_GT(last[3], strain_at_peak);
    // Loose physical bands around the paper's material (40.97 MPa, 7.58 GPa) for a 5-ball-wide specimen.
    EXPECT_GT(ucs, 10e6);
    EXPECT_LT(ucs, 100e6);
    EXPECT_GT(e, 2e9);
    EXPECT_LT(e, 15e9);
    EXPECT_GT(sim.joint_counts().cracks_tension + sim.joint_counts().cracks_shear, 0u);
    // The platens closed at the default speed, each at half of it: separation change = speed × time.
    EXPECT_NEAR(last[2], default_closing_speed(LabTestKind::Ucs) * sim.time_s(), 1e-12);
    EXPECT_FALSE(test.fault());
}

TEST(LabTest, PlatenWorkBoundsTheEnergyTheSpecimenHoldsBeforeItCracks) {
    // Energy balance while every element is bonded: the platens' work is what the specimen holds (kinetic
    // and elastic, both exact then) plus what local damping took, so never less than the first two.
    SmallUcs u;
    Simulation& sim = u.sim;
    LabTest& test = u.test;
    int checked = 0;
    while (!test.done() && sim.joint_counts().cracks_tension + sim.joint_counts().cracks_shear == 0) {
        test.step(sim);
        if (sim.step_count() % 100 != 0) continue;
        const double held = sim.kinetic_energy_j() + sim.elastic_energy_j();  // elastic: contacts and joints
        EXPECT_GE(test.platen_work_j(), held) << "step " << sim.step_count();
        EXPECT_GT(held, 0.2 * test.platen_work_j()) << "step " << sim.step_count();  // damping takes some, not all
        ++checked;
    }
    EXPECT_GT(checked, 10);
}

// Steps the small UCS to step 205, lets `inject` spoil one ball (the store index it returns), steps on until the
// test stops, and returns the fault with the spoiled ball's id.
template <class Inject>
std::pair<std::string, std::uint64_t> fault_after(Inject inject, double diameter_m = 0.008, double height_m = 0.016) {
    SmallUcs u(diameter_m, height_m);
    for (int k = 0; k < 205; ++k) u.test.step(u.sim);
    EXPECT_FALSE(u.test.done());
    const std::size_t victim = inject(u.sim.balls());
    for (int guard = 0; !u.test.done() && guard < 1000; ++guard) u.test.step(u.sim);
    EXPECT_TRUE(u.test.fault());
    EXPECT_EQ(u.test.stop_reason(), "fault");
    return {u.test.fault().value_or(""), u.sim.balls().id[victim]};
}

TEST(LabTest, ANonFiniteForceStopsTheRunNamingTheBall) {
    const auto [why, id] = fault_after([](BallStore& b) {
        const std::size_t victim = b.size() / 2;
        b.applied_force[victim] = {std::nan(""), 0.0, 0.0};
        return victim;
    });
    EXPECT_NE(why.find("ball " + std::to_string(id) + " has a non-finite"), std::string::npos) << why;
    EXPECT_NE(why.find("time step"), std::string::npos) << why;
    EXPECT_EQ(why.rfind("step 206: ball", 0), 0u) << why;  // found in the step after the injection
}

TEST(LabTest, TheFaultNamesTheFirstSpoiledBallInStoreOrderOnTwoThreads) {
    // Two balls spoiled in the two threads' halves: the threads find one each, and the message must name
    // the first in store order, as a serial pass would.
    std::size_t first = 0;
    const auto [why, id] = fault_after([&first](BallStore& b) {
        set_thread_count(2);
        EXPECT_GE(b.size(), kParallelMin);  // the check is shared among the threads at this size
        first = b.size() / 4;
        b.applied_force[first] = {std::nan(""), 0.0, 0.0};
        b.applied_force[3 * b.size() / 4] = {0.0, std::nan(""), 0.0};
        return first;
    }, 0.011, 0.016);
    set_thread_count(1);
    EXPECT_NE(why.find("ball " + std::to_string(id) + " has a non-finite"), std::string::npos) << why;
    EXPECT_EQ(why.rfind("step 206: ball", 0), 0u) << why;
}

TEST(LabTest, AnInfiniteSpinStopsTheRunInTheNextStep) {
    // Infinity, not NaN: the every-step finiteness check takes both.
    const auto [why, id] = fault_after([](BallStore& b) {
        const std::size_t victim = b.size() / 3;
        b.spin[victim] = {0.0, std::numeric_limits<double>::infinity(), 0.0};
        return victim;
    });
    EXPECT_NE(why.find(" has a non-finite"), std::string::npos) << why;
    EXPECT_EQ(why.rfind("step 206: ball", 0), 0u) << why;
}

TEST(LabTest, SmallBrazilianDiskCracksAlongTheLoadedDiameter) {
    set_thread_count(2);
    const Specimen s = small_cylinder(0.012, 0.007);
    Simulation sim = loaded(s);
    LabTestSpec spec;
    spec.kind = LabTestKind::Brazilian;
    spec.speed_m_per_s = 0.1;  // faster than the default: the band forms at this speed too (docs/validation.md)
    LabTest test(spec, s.vessel);
    run_to_end(sim, test);
    EXPECT_EQ(test.stop_reason(), "post_peak");
    double share = -1, at_peak = 0, sigma_t = 0, peak = 0;
    for (const auto& [k, v] : test.results()) {
        if (k == "central_band_share_at_peak") share = v;
        if (k == "cracks_at_peak") at_peak = v;
        if (k == "tensile_strength_pa") sigma_t = v;
        if (k == "peak_force_n") peak = v;
    }
    EXPECT_GT(at_peak, 10);
    EXPECT_GT(share, 0.5);
    EXPECT_NEAR(sigma_t, 2 * peak / (std::numbers::pi * 0.012 * 0.007), 1e-6 * sigma_t);
}

// A faceted sphere's tip ball carries the whole load at first; crushed and pushed aside, it drops the load to
// nothing, and the post-peak rule ends the test there. With stop_min_peak_force_n above that load the drop is
// not taken for failure: the plate goes on into the sphere, here to the safety stop.
TEST(LabTest, AFacetedSpheresTipCrushIsNotFailureBelowTheArmingForce) {
    set_thread_count(2);
    GenesisSpec g;
    g.vessel.shape = VesselSpec::Shape::Sphere;
    g.vessel.diameter_m = 0.012;
    g.vessel.facets = 6;
    g.flat_joint = test::paper_flat_joint();
    const Specimen s = run_genesis(g);
    const auto run = [&](double arm) {
        Simulation sim = loaded(s);
        LabTestSpec spec;
        spec.kind = LabTestKind::BallPlane;
        spec.speed_m_per_s = 0.2;
        spec.max_travel_fraction = 0.03;
        spec.stop_min_peak_force_n = arm;
        LabTest test(spec, s.vessel);
        run_to_end(sim, test);
        double peak = 0;
        for (const auto& [k, v] : test.results())
            if (k == "peak_force_n") peak = v;
        return std::make_tuple(peak, test.stop_reason(), test.sample()[2]);  // [2]: the plate's travel
    };
    const auto [tip, tip_reason, tip_travel] = run(0.0);
    const auto [peak, armed_reason, armed_travel] = run(10.0 * tip);
    EXPECT_EQ(tip_reason, "split_travel");  // the tip's drop, then twice its travel: still one piece
    EXPECT_EQ(armed_reason, "max_travel");  // the load never reached ten times the tip's
    EXPECT_LT(tip_travel, armed_travel);
    EXPECT_GE(peak, tip);
}

}  // namespace
}  // namespace crushlab
