// SIMD lanes for the kernels compiled once per instruction set (flat_joint_intact.cpp, linear_kernel.cpp):
// GCC vectors of one register, lane-wise arithmetic, selections, and whole-vector loads and stores of
// records laid end to end. Included inside each instance's namespace, under its `#pragma GCC target`, with
// CRUSHLAB_LANES and CRUSHLAB_LANE defined; it includes nothing itself.

// Lanes per vector: the instance's register width in doubles (CRUSHLAB_LANES, set before the include), so
// that the comparisons and permutations are single instructions of the ISA.
constexpr int L = CRUSHLAB_LANES;

// One double for every lane: a GCC vector of one register of the instance's ISA. Arithmetic is lane by
// lane, IEEE, with no contraction: each lane rounds exactly as the scalar reference does.
typedef double Pack __attribute__((vector_size(sizeof(double) * L)));
struct Pack3 {
    Pack x, y, z;
};
struct Pack2 {
    Pack x, y;
};

CRUSHLAB_LANE Pack3 operator+(const Pack3& a, const Pack3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
CRUSHLAB_LANE Pack3 operator-(const Pack3& a, const Pack3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
CRUSHLAB_LANE Pack3 operator*(const Pack3& a, const Pack& s) { return {a.x * s, a.y * s, a.z * s}; }
CRUSHLAB_LANE Pack3 operator*(const Pack3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
CRUSHLAB_LANE Pack3 operator/(const Pack3& a, const Pack& s) { return {a.x / s, a.y / s, a.z / s}; }
CRUSHLAB_LANE Pack dot(const Pack3& a, const Pack3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
CRUSHLAB_LANE Pack3 cross(const Pack3& a, const Pack3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
CRUSHLAB_LANE Pack norm2(const Pack3& a) { return dot(a, a); }
CRUSHLAB_LANE Pack sqrt(const Pack& v) {
    Pack r;
    for (int l = 0; l < L; ++l) r[l] = __builtin_sqrt(v[l]);
    return r;
}
CRUSHLAB_LANE Pack norm(const Pack3& a) { return sqrt(norm2(a)); }
// Lane-wise choice: mask lanes are all-ones (true) or zero (false), as comparisons of Packs give them.
typedef long long Mask __attribute__((vector_size(sizeof(double) * L)));
typedef Mask Index;  // lane numbers for permute()
CRUSHLAB_LANE Pack3 select(const Mask& m, const Pack3& a, const Pack3& b) {
    return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}

CRUSHLAB_LANE void put(Pack3& p, int l, const Vec3& v) { p.x[l] = v.x; p.y[l] = v.y; p.z[l] = v.z; }
CRUSHLAB_LANE void put(Pack2& p, int l, const Vec2& v) { p.x[l] = v.x; p.y[l] = v.y; }
CRUSHLAB_LANE Vec3 lane(const Pack3& p, int l) { return {p.x[l], p.y[l], p.z[l]}; }
CRUSHLAB_LANE Vec2 lane(const Pack2& p, int l) { return {p.x[l], p.y[l]}; }

// Contiguous lanes. When the lanes hold L consecutive records (joints, contacts), each per-record array is read and written as
// whole vectors: a field of S doubles per record (a Vec3: S = 3) spans S packs, which permutations spread
// into S component packs and back. No value passes through a lane-by-lane staging store, and no value
// changes: the path moves bits, it computes nothing.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Vec2) == 2 * sizeof(double), "packed vectors");

// Lane l of the result is lane m[l] of a (m[l] < L) or of b (m[l] − L): GCC's two-vector permutation;
// other compilers (clang builds the fuzzers) take it lane by lane.
CRUSHLAB_LANE Pack permute(const Pack& a, const Pack& b, const Index& m) {
#if defined(__GNUC__) && !defined(__clang__)
    return __builtin_shuffle(a, b, m);
#else
    Pack r;
    for (int l = 0; l < L; ++l) r[l] = m[l] < L ? a[m[l]] : b[m[l] - L];
    return r;
#endif
}

// Whole-vector loads and stores at any double's address (one unaligned move each: a memcpy of a
// staging array would let GCC copy through the stack).
typedef double UnalignedPack __attribute__((vector_size(sizeof(double) * L), aligned(alignof(double)), may_alias));
CRUSHLAB_LANE Pack load(const void* at) { return *static_cast<const UnalignedPack*>(at); }
CRUSHLAB_LANE void store(void* at, const Pack& p) { *static_cast<UnalignedPack*>(at) = p; }

// Lane l of the result takes value S·l + C of the packs laid end to end, for the lanes pack Q holds, and
// keeps `out` elsewhere (the index vector is a constant once the loop is unrolled).
template <int S, int C, int Q>
CRUSHLAB_LANE Pack take_lanes(const Pack& out, const Pack& in) {
    Index m;
    for (int l = 0; l < L; ++l) {
        const int f = S * l + C;
        m[l] = f / L == Q ? L + f % L : l;
    }
    return permute(out, in, m);
}
template <int S, int C, int Q>
CRUSHLAB_LANE Pack component(const Pack* flat, const Pack& out) {
    const Pack next = take_lanes<S, C, Q>(out, flat[Q]);
    if constexpr (Q < (S * (L - 1) + C) / L) return component<S, C, Q + 1>(flat, next);
    else return next;
}
/// comp[C][l] = value S·l + C of the S packs `flat` (a stride-S deinterleave).
template <int S, int C = 0>
CRUSHLAB_LANE void deinterleave(const Pack* flat, Pack* comp) {
    comp[C] = component<S, C, C / L>(flat, Pack{});
    if constexpr (C + 1 < S) deinterleave<S, C + 1>(flat, comp);
}
// Value j of flat pack Q is component (Q·L + j) mod S of lane (Q·L + j) / S: the inverse.
template <int S, int Q, int C>
CRUSHLAB_LANE Pack put_lanes(const Pack* comp, const Pack& out) {
    Index m;
    for (int j = 0; j < L; ++j) {
        const int f = Q * L + j;
        m[j] = f % S == C ? L + f / S : j;
    }
    const Pack next = permute(out, comp[C], m);
    if constexpr (C + 1 < S) return put_lanes<S, Q, C + 1>(comp, next);
    else return next;
}
template <int S, int Q = 0>
CRUSHLAB_LANE void interleave(const Pack* comp, Pack* flat) {
    flat[Q] = put_lanes<S, Q, 0>(comp, Pack{});
    if constexpr (Q + 1 < S) interleave<S, Q + 1>(comp, flat);
}
/// The S-double fields of records k0 … k0 + L − 1 (joints, contacts), from `at` (record k0's first double), as
/// S components.
template <int S>
CRUSHLAB_LANE void load_fields(const void* at, Pack* comp) {
    Pack flat[S];
    for (int q = 0; q < S; ++q) flat[q] = load(static_cast<const char*>(at) + q * sizeof(Pack));
    deinterleave<S>(flat, comp);
}
template <int S>
CRUSHLAB_LANE void store_fields(void* at, const Pack* comp) {
    Pack flat[S];
    interleave<S>(comp, flat);
    for (int q = 0; q < S; ++q) store(static_cast<char*>(at) + q * sizeof(Pack), flat[q]);
}
CRUSHLAB_LANE Pack3 load_vec3(const Vec3* at) {
    Pack c[3];
    load_fields<3>(at, c);
    return {c[0], c[1], c[2]};
}
CRUSHLAB_LANE Pack2 load_vec2(const Vec2* at) {
    Pack c[2];
    load_fields<2>(at, c);
    return {c[0], c[1]};
}
CRUSHLAB_LANE void store_vec3(Vec3* at, const Pack3& v) {
    const Pack c[3] = {v.x, v.y, v.z};
    store_fields<3>(at, c);
}
CRUSHLAB_LANE void store_vec2(Vec2* at, const Pack2& v) {
    const Pack c[2] = {v.x, v.y};
    store_fields<2>(at, c);
}

// Ball records of kBallRecord doubles (flat_joint.hpp's JointBallView::packed): position, radius, velocity,
// spin. Lane l of the results takes ball at[l]'s: the records are read as whole vectors of four doubles and
// transposed in registers (no lane passes through a staging store) where the lane count allows it.
CRUSHLAB_LANE void quad_columns(const double* const* rows, int offset, Pack* col) {
#if CRUSHLAB_LANES == 4
    Pack q[4];
    for (int l = 0; l < 4; ++l) q[l] = load(rows[l] + offset);
    const Pack t0 = permute(q[0], q[1], Index{0, 4, 2, 6}), t1 = permute(q[0], q[1], Index{1, 5, 3, 7});
    const Pack t2 = permute(q[2], q[3], Index{0, 4, 2, 6}), t3 = permute(q[2], q[3], Index{1, 5, 3, 7});
    col[0] = permute(t0, t2, Index{0, 1, 4, 5});
    col[1] = permute(t1, t3, Index{0, 1, 4, 5});
    col[2] = permute(t0, t2, Index{2, 3, 6, 7});
    col[3] = permute(t1, t3, Index{2, 3, 6, 7});
#elif CRUSHLAB_LANES == 2
    const Pack lo0 = load(rows[0] + offset), hi0 = load(rows[0] + offset + 2);
    const Pack lo1 = load(rows[1] + offset), hi1 = load(rows[1] + offset + 2);
    col[0] = permute(lo0, lo1, Index{0, 2});
    col[1] = permute(lo0, lo1, Index{1, 3});
    col[2] = permute(hi0, hi1, Index{0, 2});
    col[3] = permute(hi0, hi1, Index{1, 3});
#else
    for (int c = 0; c < 4; ++c)
        for (int l = 0; l < L; ++l) col[c][l] = rows[l][offset + c];
#endif
}
// Position and radius, then velocity and spin, of the balls whose records `rows` point at.
CRUSHLAB_LANE void ball_places(const double* const* rows, Pack3& position, Pack& radius) {
    Pack c[4];
    quad_columns(rows, 0, c);
    position = {c[0], c[1], c[2]};
    radius = c[3];
}
CRUSHLAB_LANE void ball_motions(const double* const* rows, Pack3& velocity, Pack3& spin) {
    Pack c[4];
    quad_columns(rows, 4, c);
    velocity = {c[0], c[1], c[2]};
    quad_columns(rows, 6, c);  // doubles 6–9: v_z, then the spin
    spin = {c[1], c[2], c[3]};
}
CRUSHLAB_LANE void ball_lanes(const double* const* rows, Pack3& position, Pack& radius, Pack3& velocity, Pack3& spin) {
    ball_places(rows, position, radius);
    ball_motions(rows, velocity, spin);
}

// One byte a lane (0 or 1: the tables' flags), read and written as one small vector and widened to, or
// narrowed from, a lane mask.
typedef unsigned char Flags __attribute__((vector_size(L)));
CRUSHLAB_LANE Mask load_flags(const std::uint8_t* at) {
    Flags f;
    __builtin_memcpy(&f, at, sizeof f);
    return __builtin_convertvector(f, Mask) != 0;
}
CRUSHLAB_LANE void store_flags(std::uint8_t* at, const Mask& m) {
    const Flags f = __builtin_convertvector(m & 1, Flags);
    __builtin_memcpy(at, &f, sizeof f);
}

// True when any lane of the mask is set.
CRUSHLAB_LANE bool any(const Mask& m) {
    for (int l = 0; l < L; ++l)
        if (m[l]) return true;
    return false;
}
