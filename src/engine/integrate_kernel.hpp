#pragma once
/// \file The integration kernel: the leap-frog update of several consecutive free balls at once, in SIMD
/// lanes, compiled once per instruction set (core/kernel_isa.hpp). It gives the bits of Simulation's
/// ball-by-ball update (the reference, which also takes fixed and rigidly rotated balls).
#include <cstddef>

#include "model/ball_store.hpp"

namespace crushlab {

/// Balls the kernel takes at once.
inline constexpr int kBallLanes = 8;

/// Updates balls first … first + kBallLanes − 1 of `b`, none of them fixed in any direction nor under a
/// rigid rotation: velocity and spin from the contact, applied and gravity forces with local damping α,
/// then the position.
void integrate_free_balls(BallStore& b, std::size_t first, double dt, double alpha, const Vec3& gravity);

}  // namespace crushlab
