// Simulation::save_state / load_state: the engine part of a checkpoint.
#include "engine/simulation.hpp"
#include "core/binary_archive.hpp"

namespace crushlab {
namespace {

// The arrays of each table, in one fixed order for writing and reading.
template <class Balls, class F>
void ball_arrays(Balls& b, F&& f) {
    f(b.id); f(b.position); f(b.velocity); f(b.spin); f(b.force); f(b.moment); f(b.applied_force);
    f(b.applied_moment); f(b.start_position); f(b.radius); f(b.mass); f(b.inertia); f(b.density); f(b.fixed);
}
template <class Contacts, class F>
void contact_arrays(Contacts& c, F&& f) {
    f(c.ball1); f(c.ball2); f(c.shear_force); f(c.normal); f(c.force); f(c.moment1); f(c.moment2);
    f(c.normal_force); f(c.touching);
}
template <class Contacts, class F>
void wall_contact_arrays(Contacts& c, F&& f) {
    f(c.ball); f(c.wall); f(c.shear_force); f(c.normal); f(c.reference_overlap); f(c.force); f(c.moment); f(c.energy);
    f(c.touching);
}

}  // namespace

void Simulation::save_state(BinaryWriter& w) const {
    auto put = [&w](const auto& v) { w.put_vector(v); };
    w.put(static_cast<std::uint64_t>(balls_.size()));
    w.put(static_cast<std::uint64_t>(balls_.rotated.size()));
    ball_arrays(balls_, put);
    w.put(static_cast<std::uint64_t>(walls_.size()));
    for (const Wall& wall : walls_) {
        w.put(wall.point_m); w.put(wall.normal); w.put(wall.velocity_m_per_s); w.put(wall.force_n); w.put(wall.start_point_m);
    }
    if (parked_pairs_.empty()) {
        contact_arrays(contacts_, put);
    } else {  // the table the parked pairs would have joined: the state a resumed run needs is the same
        const BallContacts settled = settled_contacts();
        contact_arrays(settled, put);
    }
    wall_contact_arrays(wall_contacts_, put);
    w.put(static_cast<std::int32_t>(joints_.elements_per_joint));
    for_each_array(joints_, put, put);
    w.put(joint_counts_);
    w.put(static_cast<std::uint64_t>(bonds_.size()));
    put(bonds_.ball1); put(bonds_.ball2); put(bonds_.bond); put(bonds_.force); put(bonds_.moment2);
    put(reference_positions_);
    put(wall_reference_points_);
    put(stress_free_pending_);
    w.put(static_cast<std::uint8_t>(neighbours_valid_));
    w.put(built_skin_); w.put(time_); w.put(dt_); w.put(step_); w.put(last_dt_step_); w.put(rebuilds_);
}

void Simulation::load_state(BinaryReader& r) {
    const auto balls = r.get<std::uint64_t>();
    if (balls != balls_.size()) r.fail("it holds " + std::to_string(balls) + " balls, the run's specimen " + std::to_string(balls_.size()));
    if (r.get<std::uint64_t>() != 0 || !balls_.rotated.empty()) r.fail("rigidly rotated balls cannot be checkpointed");
    const std::vector<std::uint64_t> ids = balls_.id;
    auto get = [&r](auto& v) { r.get_vector(v); };
    ball_arrays(balls_, get);
    if (balls_.id != ids) r.fail("its balls are not the run's specimen's (ids differ)");
    for (const auto* v : {&balls_.position, &balls_.velocity, &balls_.spin, &balls_.force, &balls_.moment,
                          &balls_.applied_force, &balls_.applied_moment, &balls_.start_position})
        if (v->size() != balls) r.fail("a ball array has the wrong length");
    if (balls_.radius.size() != balls || balls_.mass.size() != balls || balls_.inertia.size() != balls ||
        balls_.density.size() != balls || balls_.fixed.size() != balls)
        r.fail("a ball array has the wrong length");
    if (r.get<std::uint64_t>() != walls_.size()) r.fail("its wall count differs from the run's");
    for (Wall& wall : walls_) {
        wall.point_m = r.vec3(); wall.normal = r.vec3(); wall.velocity_m_per_s = r.vec3(); wall.force_n = r.vec3();
        wall.start_point_m = r.vec3();
    }
    contact_arrays(contacts_, get);
    parked_pairs_.clear();
    wall_contact_arrays(wall_contacts_, get);
    for (std::size_t k = 0; k < contacts_.size(); ++k)
        if (contacts_.ball1[k] >= balls || contacts_.ball2[k] >= balls) r.fail("a contact names a ball that is not there");
    for (std::size_t k = 0; k < wall_contacts_.ball.size(); ++k)
        if (wall_contacts_.ball[k] >= balls || wall_contacts_.wall[k] >= walls_.size()) r.fail("a wall contact names a ball or wall that is not there");
    if (r.get<std::int32_t>() != joints_.elements_per_joint) r.fail("its joints have another element layout");
    for_each_array(joints_, get, get);
    for (std::size_t k = 0; k < joints_.size(); ++k)
        if (joints_.ball1[k] >= balls || joints_.ball2[k] >= balls) r.fail("a joint names a ball that is not there");
    joint_counts_ = r.get<JointCounts>();
    // The parallel bonds: as many as the run's (both come from the same case and specimen). Checkpoints of
    // format 6 and older predate them and hold none.
    const bool has_bonds_section = r.format_version() == 0 || r.format_version() >= 7;
    if (!has_bonds_section && bonds_.size() != 0) r.fail("it predates parallel bonds, and this run has them");
    if (has_bonds_section) {
        if (r.get<std::uint64_t>() != bonds_.size()) r.fail("its parallel bonds are not the run's (their count differs)");
        get(bonds_.ball1); get(bonds_.ball2); get(bonds_.bond); get(bonds_.force); get(bonds_.moment2);
    }
    if (bonds_.ball1.size() != bonds_.size() || bonds_.ball2.size() != bonds_.size() || bonds_.force.size() != bonds_.size() ||
        bonds_.moment2.size() != bonds_.size())
        r.fail("a parallel-bond array has the wrong length");
    for (std::size_t k = 0; k < bonds_.size(); ++k)
        if (bonds_.ball1[k] >= balls || bonds_.ball2[k] >= balls) r.fail("a parallel bond names a ball that is not there");
    get(reference_positions_);
    get(wall_reference_points_);
    get(stress_free_pending_);
    neighbours_valid_ = r.get<std::uint8_t>() != 0;
    built_skin_ = r.get<double>(); time_ = r.get<double>(); dt_ = r.get<double>();
    step_ = r.get<std::uint64_t>(); last_dt_step_ = r.get<std::uint64_t>(); rebuilds_ = r.get<std::uint64_t>();
    // Derived data: rebuilt exactly as a step builds them.
    adjacency_.build(contacts_, balls);
    wall_adjacency_.build(wall_contacts_, balls);
    joint_adjacency_.build(joints_.ball1, joints_.ball2, balls, joints_.active.data());
    joint_delete_.assign(joints_.size(), 0);
    bond_adjacency_.build(bonds_.ball1, bonds_.ball2, balls);
}

}  // namespace crushlab
