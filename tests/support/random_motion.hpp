#pragma once
// Balls set moving at random: the squeezed and flung packings of the kernel tests.
#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "genesis/random_packing.hpp"

namespace crushlab::test {

/// The balls with each velocity component uniform in ±speed [m/s] and each spin component in ±spin
/// [rad/s], drawn from one generator of `seed` ball by ball (velocity x, y, z, then spin x, y, z).
inline std::vector<BallSpec> with_random_motion(std::vector<BallSpec> balls, std::uint64_t seed, double speed, double spin) {
    Rng rng(seed);
    for (BallSpec& b : balls) {
        b.velocity_m_per_s = {rng.uniform(-speed, speed), rng.uniform(-speed, speed), rng.uniform(-speed, speed)};
        b.spin_rad_per_s = {rng.uniform(-spin, spin), rng.uniform(-spin, spin), rng.uniform(-spin, spin)};
    }
    return balls;
}

}  // namespace crushlab::test
