// The integration kernel's body. integrate_kernel.cpp includes it once per instruction set, each time in
// its own namespace, under its own `#pragma GCC target` and with its own lane count, right after
// core/simd_lanes.inl; it includes nothing itself.
//
// Every arithmetic expression is the one of Simulation::integrate and its damping, in the same order, and
// the build compiles without floating-point contraction: each lane gives the reference's bits.

static_assert(kBallLanes % L == 0, "the engine's groups split into whole vectors");

CRUSHLAB_LANE Pack abs(const Pack& v) {
    Pack r;
    for (int l = 0; l < L; ++l) r[l] = __builtin_fabs(v[l]);
    return r;
}
// F_d = F − α·|F|·sign(v); F itself when α or v is zero.
CRUSHLAB_LANE Pack damped(const Pack& f, const Pack& v, double alpha) {
    const Pack sign = v > 0.0 ? Pack{} + 1.0 : Pack{} - 1.0;
    const Pack d = f - alpha * abs(f) * sign;
    return (alpha == 0.0) | (v == 0.0) ? f : d;
}
CRUSHLAB_LANE Pack3 damped(const Pack3& f, const Pack3& v, double alpha) {
    return {damped(f.x, v.x, alpha), damped(f.y, v.y, alpha), damped(f.z, v.z, alpha)};
}

CRUSHLAB_LANE void integrate_body(BallStore& b, std::size_t i0, double dt, double alpha, const Vec3& g) {
    const Pack mass = load(&b.mass[i0]), inertia = load(&b.inertia[i0]);
    const Pack3 gravity{Pack{} + g.x, Pack{} + g.y, Pack{} + g.z};
    const Pack3 f = load_vec3(&b.force[i0]) + load_vec3(&b.applied_force[i0]) + gravity * mass;
    const Pack3 m = load_vec3(&b.moment[i0]) + load_vec3(&b.applied_moment[i0]);
    Pack3 v = load_vec3(&b.velocity[i0]);
    Pack3 w = load_vec3(&b.spin[i0]);
    // A component a ball is fixed in keeps its value (kFixVelocityX << c, kFixSpinX << c).
    Mask fix_v[3], fix_w[3];
    for (int c = 0; c < 3; ++c)
        for (int l = 0; l < L; ++l) {
            const unsigned flags = b.fixed[i0 + static_cast<std::size_t>(l)];
            fix_v[c][l] = flags & (kFixVelocityX << c) ? -1 : 0;
            fix_w[c][l] = flags & (kFixSpinX << c) ? -1 : 0;
        }
    const Pack3 dv = damped(f, v, alpha) / mass * dt;
    const Pack3 dw = damped(m, w, alpha) / inertia * dt;
    v = {fix_v[0] ? v.x : v.x + dv.x, fix_v[1] ? v.y : v.y + dv.y, fix_v[2] ? v.z : v.z + dv.z};
    w = {fix_w[0] ? w.x : w.x + dw.x, fix_w[1] ? w.y : w.y + dw.y, fix_w[2] ? w.z : w.z + dw.z};
    store_vec3(&b.velocity[i0], v);
    store_vec3(&b.spin[i0], w);
    store_vec3(&b.position[i0], load_vec3(&b.position[i0]) + v * dt);
}

// The engine's group of kBallLanes balls, in vectors of L.
void integrate_steps(BallStore& b, std::size_t first, double dt, double alpha, const Vec3& g) {
    for (int k = 0; k < kBallLanes; k += L) integrate_body(b, first + static_cast<std::size_t>(k), dt, alpha, g);
}
