#pragma once
/// \file Seeded random numbers. Every random choice in crushlab takes an explicit seed.
#include <cmath>
#include <cstdint>

namespace crushlab {

/// xoshiro256** seeded through splitmix64: fast, small state, identical on every platform.
class Rng {
public:
    explicit Rng(std::uint64_t seed) {
        for (auto& s : state_) s = splitmix64(seed);
    }
    /// Next raw 64-bit value.
    std::uint64_t next() {
        const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
        const std::uint64_t t = state_[1] << 17;
        state_[2] ^= state_[0];
        state_[3] ^= state_[1];
        state_[1] ^= state_[2];
        state_[0] ^= state_[3];
        state_[2] ^= t;
        state_[3] = rotl(state_[3], 45);
        return result;
    }
    /// Uniform in [0, 1), 53 random bits.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// Standard normal deviate (Box–Muller on two uniforms; no cached second value, so the stream
    /// position depends only on the number of calls).
    double normal() {
        const double u1 = 1.0 - uniform();  // (0, 1]
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
    }
    /// Normal deviate of the given mean and standard deviation, redrawn until ≥ 0 (std 0: the mean).
    double normal_non_negative(double mean, double std_dev) {
        if (std_dev <= 0.0) return mean;
        for (;;) {
            const double v = mean + std_dev * normal();
            if (v >= 0.0) return v;
        }
    }
    /// Uniform integer in [0, n), n > 0 (rejection sampling: exactly uniform).
    std::uint64_t below(std::uint64_t n) {
        const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
        std::uint64_t v = next();
        while (v >= limit) v = next();
        return v % n;
    }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    static std::uint64_t splitmix64(std::uint64_t& x) {
        std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    std::uint64_t state_[4]{};
};

}  // namespace crushlab
