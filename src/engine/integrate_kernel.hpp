#pragma once
/// \file The integration kernel: the leap-frog update of several consecutive free balls at once, in SIMD
/// lanes, compiled once per instruction set (core/kernel_isa.hpp). It gives the bits of Simulation's
/// ball-by-ball update (the reference, which also takes the rigidly rotated balls).
#include <cstddef>

#include "model/ball_store.hpp"

namespace crushlab {

/// Balls the kernel takes at once.
inline constexpr int kBallLanes = 8;

/// Updates balls first … first + kBallLanes − 1 of `b`, none of them under a rigid rotation: velocity and
/// spin from the contact, applied and gravity forces with local damping α (a fixed component keeps its
/// value), then the position.
void integrate_balls(BallStore& b, std::size_t first, double dt, double alpha, const Vec3& gravity);

}  // namespace crushlab
