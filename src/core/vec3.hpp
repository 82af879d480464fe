#pragma once
/// \file Small fixed-size vector and rotation math used everywhere in crushlab.
#include <cmath>

namespace crushlab {

/// A 3-vector of doubles (positions [m], velocities [m/s], forces [N], ...).
struct Vec3 {
    double x = 0.0, y = 0.0, z = 0.0;

    constexpr double& operator[](int k) { return k == 0 ? x : (k == 1 ? y : z); }
    constexpr double operator[](int k) const { return k == 0 ? x : (k == 1 ? y : z); }

    constexpr Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
    constexpr Vec3& operator-=(const Vec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
    constexpr Vec3& operator*=(double s) { x *= s; y *= s; z *= s; return *this; }
};

constexpr Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
constexpr Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3 operator*(Vec3 a, double s) { return a *= s; }
constexpr Vec3 operator*(double s, Vec3 a) { return a *= s; }
constexpr Vec3 operator/(const Vec3& a, double s) { return {a.x / s, a.y / s, a.z / s}; }
constexpr bool operator==(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double norm2(const Vec3& a) { return dot(a, a); }
inline double norm(const Vec3& a) { return std::sqrt(norm2(a)); }
/// Unit vector along a; a must not be zero.
inline Vec3 normalized(const Vec3& a) { return a / norm(a); }

/// Components of an in-plane vector in a contact's own frame (t1, t2): the flat joint stores its shear
/// and bending state this way, so that the state follows the frame with no per-vector rotation.
struct Vec2 {
    double x = 0.0, y = 0.0;

    constexpr Vec2& operator+=(const Vec2& o) { x += o.x; y += o.y; return *this; }
    constexpr Vec2& operator-=(const Vec2& o) { x -= o.x; y -= o.y; return *this; }
};
constexpr Vec2 operator+(Vec2 a, const Vec2& b) { return a += b; }
constexpr Vec2 operator-(Vec2 a, const Vec2& b) { return a -= b; }
constexpr Vec2 operator*(const Vec2& a, double s) { return {a.x * s, a.y * s}; }
constexpr bool operator==(const Vec2& a, const Vec2& b) { return a.x == b.x && a.y == b.y; }
constexpr double norm2(const Vec2& a) { return a.x * a.x + a.y * a.y; }
inline double norm(const Vec2& a) { return std::sqrt(norm2(a)); }

/// Rotates v by the angle |w| about the axis w/|w| (Rodrigues' formula, exact for any angle).
inline Vec3 rotate_by_vector(const Vec3& v, const Vec3& w) {
    const double angle = norm(w);
    if (angle == 0.0) return v;
    const Vec3 k = w / angle;
    const double c = std::cos(angle), s = std::sin(angle);
    return v * c + cross(k, v) * s + k * (dot(k, v) * (1.0 - c));
}

/// The rotation that carries vectors stored in a contact's tangent plane from one step's frame to the
/// next: first the two bodies' mean incremental rotation mean_rotation [rad, axis·angle], then the minimal
/// rotation taking that rotated old normal onto new_normal. Both rotations are exact, so magnitudes are
/// kept to rounding. Built once per contact per step and applied to each stored vector.
class ContactFrameRotation {
public:
    ContactFrameRotation(const Vec3& old_normal, const Vec3& new_normal, const Vec3& mean_rotation) {
        // Rodrigues with w = mean_rotation, θ = |w|: R v = v cos θ + (w × v) sin θ/θ + w (w·v)(1 − cos θ)/θ².
        // A step turns a contact by a tiny angle; there the two factors come from their Taylor series in θ²,
        // whose first omitted terms (θ⁶/5040, θ⁶/40320) are below 1e-21 for θ < 1e-3: exact to rounding,
        // with no square root, division or sine.
        spin_w_ = mean_rotation;
        const double theta2 = norm2(mean_rotation);
        spin_ = theta2 > 0.0;
        if (theta2 < 1e-6) {
            spin_cos_ = 1.0 - theta2 * (0.5 - theta2 * (1.0 / 24.0 - theta2 * (1.0 / 720.0)));
            spin_sinc_ = 1.0 - theta2 * (1.0 / 6.0 - theta2 * (1.0 / 120.0));
            spin_versine_ = 0.5 - theta2 * (1.0 / 24.0 - theta2 * (1.0 / 720.0));
        } else {
            const double angle = std::sqrt(theta2);
            spin_cos_ = std::cos(angle);
            spin_sinc_ = std::sin(angle) / angle;
            spin_versine_ = (1.0 - spin_cos_) / theta2;
        }
        const Vec3 spun_normal = spin(old_normal);
        tilt_axis_ = cross(spun_normal, new_normal);  // |axis| = sin(tilt)
        tilt_cos_ = dot(spun_normal, new_normal);
        tilt_ = tilt_cos_ > -1.0 + 1e-15;
        if (tilt_) tilt_scale_ = 1.0 / (1.0 + tilt_cos_);
    }
    Vec3 operator()(const Vec3& v) const {
        const Vec3 w = spin(v);
        if (!tilt_) return w;
        return w * tilt_cos_ + cross(tilt_axis_, w) + tilt_axis_ * (dot(tilt_axis_, w) * tilt_scale_);
    }

private:
    Vec3 spin(const Vec3& v) const {
        if (!spin_) return v;
        return v * spin_cos_ + cross(spin_w_, v) * spin_sinc_ + spin_w_ * (dot(spin_w_, v) * spin_versine_);
    }
    bool spin_ = false, tilt_ = false;
    Vec3 spin_w_, tilt_axis_;
    double spin_cos_ = 1.0, spin_sinc_ = 1.0, spin_versine_ = 0.5, tilt_cos_ = 1.0, tilt_scale_ = 0.5;
};

/// Rotates v by the minimal rotation that takes unit vector from onto unit vector to (the rotation about
/// from × to). Exact; for from == -to it is undefined and v is returned.
inline Vec3 rotate_minimal(const Vec3& v, const Vec3& from, const Vec3& to) {
    return ContactFrameRotation(from, to, {})(v);
}

/// Carries one vector with a ContactFrameRotation (see there).
inline Vec3 follow_contact_frame(const Vec3& v, const Vec3& old_normal, const Vec3& new_normal,
                                 const Vec3& mean_rotation) {
    return ContactFrameRotation(old_normal, new_normal, mean_rotation)(v);
}

}  // namespace crushlab
