// The linear-contact kernel's body. linear_kernel.cpp includes it once per instruction set, each time in
// its own namespace, under its own `#pragma GCC target` and with its own lane count, right after
// core/simd_lanes.inl; it includes nothing itself.
//
// Every arithmetic expression is the one of the reference path (Simulation's contact-by-contact step,
// linear_force and ContactFrameRotation), in the same order, and the build compiles without
// floating-point contraction; so each lane gives the reference's bits at any vector width. The
// reference's branches become lane selections: a pair out of contact gets the zeros the reference leaves
// in its slots, a stored shear force of zero skips the frame rotation, a zero spin or a normal turned over
// skips its part of it; a large spin (θ² ≥ 1e-6) takes the cosine and sine of the lane's angle.

static_assert(kContactLanes % L == 0, "the engine's groups split into whole vectors");

// The Rodrigues spin of ContactFrameRotation (small-angle series), for a stored vector v.
struct LaneSpin {
    Pack3 w;
    Pack cos, sinc, versine;
    Mask on;
    CRUSHLAB_LANE Pack3 operator()(const Pack3& v) const {
        return select(on, v * cos + cross(w, v) * sinc + w * (dot(w, v) * versine), v);
    }
};

// Contacts k0 … k0 + L − 1.
CRUSHLAB_LANE void linear_body(BallContacts& c, std::size_t k0, const JointBallView& b, const LinearParams& p,
                               double dt) {
    Pack3 p_i, p_j, v_i, v_j, w_i, w_j;
    Pack r_i, r_j;
    const double* rows_i[L];
    const double* rows_j[L];
    for (int l = 0; l < L; ++l) {
        const std::size_t k = k0 + static_cast<std::size_t>(l);
        rows_i[l] = b.packed + kBallRecord * static_cast<std::size_t>(c.ball1[k]);
        rows_j[l] = b.packed + kBallRecord * static_cast<std::size_t>(c.ball2[k]);
    }
    const Mask was = load_flags(&c.touching[k0]);
    ball_places(rows_i, p_i, r_i);
    ball_places(rows_j, p_j, r_j);
    const Pack3 d = p_j - p_i;
    const Pack dist = norm(d);
    const Pack overlap = r_i + r_j - dist;
    const Mask touch = ~(overlap <= 0.0) & (dist != 0.0);
    const Pack3 zero{};
    if (!any(touch)) {
        if (!any(was)) return;  // apart and already cleared: nothing to store
        store_vec3(&c.shear_force[k0], zero);
        store_vec3(&c.force[k0], zero);
        store_vec3(&c.moment1[k0], zero);
        store_vec3(&c.moment2[k0], zero);
        store(&c.normal_force[k0], Pack{});
        store_flags(&c.touching[k0], Mask{});
        return;
    }
    ball_motions(rows_i, v_i, w_i);
    ball_motions(rows_j, v_j, w_j);
    // Kinematics (Simulation::compute_contact_forces).
    const Pack3 n = d / dist;
    const Pack3 xc = p_i + n * (r_i - 0.5 * overlap);
    const Pack3 vrel = (v_j + cross(w_j, xc - p_j)) - (v_i + cross(w_i, xc - p_i));
    const Pack3 step_disp = vrel * dt;
    const Pack3 shear_inc = step_disp - n * dot(step_disp, n);
    const Pack3 mean = (w_i + w_j) * (0.5 * dt);
    const Pack r_min = r_j < r_i ? r_j : r_i;
    const Pack kn = std::numbers::pi * r_min * r_min * p.effective_modulus_pa / (r_i + r_j);
    const Pack3 normal_old = load_vec3(&c.normal[k0]);
    const Pack3 n_old = select(was, normal_old, n);

    // The frame rotation (ContactFrameRotation): spin by the mean rotation, then tilt onto n. A step
    // turns a contact by a tiny angle, where the spin's factors come from their series; a lane turned by
    // 1e-3 rad or more takes the cosine and sine, lane by lane, as the reference does.
    const Pack theta2 = norm2(mean);
    LaneSpin spin{mean, 1.0 - theta2 * (0.5 - theta2 * (1.0 / 24.0 - theta2 * (1.0 / 720.0))),
                  1.0 - theta2 * (1.0 / 6.0 - theta2 * (1.0 / 120.0)),
                  0.5 - theta2 * (1.0 / 24.0 - theta2 * (1.0 / 720.0)), theta2 > 0.0};
    if (any(theta2 >= 1e-6)) {
        for (int l = 0; l < L; ++l) {
            if (!(theta2[l] >= 1e-6)) continue;
            const double angle = __builtin_sqrt(theta2[l]);
            spin.cos[l] = __builtin_cos(angle);
            spin.sinc[l] = __builtin_sin(angle) / angle;
            spin.versine[l] = (1.0 - spin.cos[l]) / theta2[l];
        }
    }
    const Pack3 spun_normal = spin(n_old);
    const Pack3 tilt_axis = cross(spun_normal, n);
    const Pack tilt_cos = dot(spun_normal, n);
    const Mask tilts = tilt_cos > -1.0 + 1e-15;
    const Pack tilt_scale = 1.0 / (1.0 + tilt_cos);

    // The law (linear_force).
    const Pack3 shear_old = load_vec3(&c.shear_force[k0]);
    const Mask no_shear = (shear_old.x == 0.0) & (shear_old.y == 0.0) & (shear_old.z == 0.0);
    const Pack fn = kn * overlap;
    const Pack3 spun = spin(shear_old);
    const Pack3 tilted = select(
        tilts, spun * tilt_cos + cross(tilt_axis, spun) + tilt_axis * (dot(tilt_axis, spun) * tilt_scale), spun);
    Pack3 fs = select(no_shear, zero, tilted);
    fs = fs - shear_inc * (kn / p.stiffness_ratio);
    const Pack limit = p.friction * fn;
    const Pack fs_mag2 = norm2(fs);
    const Mask slides = fs_mag2 > limit * limit;
    if (any(slides)) {  // a square root and a division the lanes that stick do not need
        const Pack scale = fs_mag2 > 0.0 ? limit / sqrt(fs_mag2) : Pack{};
        fs = select(slides, fs * scale, fs);
    }
    const Pack3 force = n * fn + fs;

    // Results, with the zeros of a pair out of contact.
    store_vec3(&c.force[k0], select(touch, force, zero));
    store_vec3(&c.moment2[k0], select(touch, cross(xc - p_j, force), zero));
    store_vec3(&c.moment1[k0], select(touch, cross(xc - p_i, Pack3{-force.x, -force.y, -force.z}), zero));
    store(&c.normal_force[k0], touch ? fn : Pack{});
    store_vec3(&c.shear_force[k0], select(touch, fs, zero));
    store_vec3(&c.normal[k0], select(touch, n, normal_old));
    store_flags(&c.touching[k0], touch);
}

// The engine's group of kContactLanes contacts, in vectors of L.
void linear_steps(BallContacts& c, std::size_t first, const JointBallView& b, const LinearParams& p, double dt) {
    for (int g = 0; g < kContactLanes; g += L) linear_body(c, first + static_cast<std::size_t>(g), b, p, dt);
}
