#pragma once
/// \file The linear-contact kernel: the linear law (linear.hpp) of several consecutive ball–ball contacts
/// of the contact table at once, in SIMD lanes, compiled once per instruction set (core/kernel_isa.hpp).
/// It gives the bits of Simulation's contact-by-contact path (the reference, kept beside it for tests).
#include <cstddef>

#include "contact/flat_joint.hpp"
#include "contact/linear.hpp"
#include "model/contact_table.hpp"

namespace crushlab {

/// Contacts the kernel takes at once.
inline constexpr int kContactLanes = 8;

/// Steps contacts first … first + kContactLanes − 1 of `c` (all present): their kinematics from the balls,
/// the linear law, and every per-step result the reference path writes (force, moments, normal force, normal,
/// touching, shear force), bit for bit those of the reference path.
void linear_contact_steps(BallContacts& c, std::size_t first, const JointBallView& balls, const LinearParams& p,
                          double dt);

}  // namespace crushlab
