// The intact-joint kernel (flat_joint.hpp): the joint step of several whole joints at once, in SIMD lanes.
// Its body is flat_joint_intact_kernel.inl, compiled here once per instruction set; this file picks the
// instance the CPU can run.
#include <algorithm>
#include <cstdint>

#define CRUSHLAB_LANE inline __attribute__((always_inline))

#include "contact/flat_joint.hpp"
#include "core/kernel_isa.hpp"

// The lane helpers below pass GCC vectors by value inside this file only; their ABI does not matter.
#pragma GCC diagnostic ignored "-Wpsabi"
// GCC 12 takes a lane written into a vector (initialised or not) for a read of the whole vector.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

// One instance of the kernel per instruction set, picked once at run time by what the CPU has. Each is
// compiled under its own target (not with target_clones, which lowers the vector comparisons for the base
// ISA before cloning). Without contraction every instance rounds alike: the choice changes no bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(CRUSHLAB_NO_CLONES)
#define CRUSHLAB_MULTI_ISA 1
#endif

namespace crushlab {

#ifdef CRUSHLAB_MULTI_ISA
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
namespace intact_v4 {
#define CRUSHLAB_LANES 8  // one AVX-512 register
#include "core/simd_lanes.inl"
#include "contact/flat_joint_intact_kernel.inl"
}  // namespace intact_v4
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
namespace intact_v3 {
#undef CRUSHLAB_LANES
#define CRUSHLAB_LANES 4  // one AVX2 register
#include "core/simd_lanes.inl"
#include "contact/flat_joint_intact_kernel.inl"
}  // namespace intact_v3
#pragma GCC pop_options
#endif
namespace intact_base {
#undef CRUSHLAB_LANES
#define CRUSHLAB_LANES 2  // one SSE2 register
#include "core/simd_lanes.inl"
#include "contact/flat_joint_intact_kernel.inl"
}  // namespace intact_base

namespace {

using IntactKernel = std::uint32_t (*)(JointTable&, const std::uint32_t*, int, const JointBallView&, double, double,
                                       std::uint8_t*);

IntactKernel kernel_for(KernelIsa isa) {
    switch (isa) {
#ifdef CRUSHLAB_MULTI_ISA
        case KernelIsa::X86_64_V4: return intact_v4::intact_steps;
        case KernelIsa::X86_64_V3: return intact_v3::intact_steps;
#endif
        default: return intact_base::intact_steps;
    }
}

}  // namespace

std::uint32_t flat_joint_intact_steps(JointTable& t, const std::uint32_t* joints, int count, const JointBallView& balls,
                                      double dt, double stiffness_ratio, std::uint8_t* delete_joint) {
    return kernel_for(simd_kernel_isa())(t, joints, std::clamp(count, 1, kJointLanes), balls, dt, stiffness_ratio, delete_joint);
}

}  // namespace crushlab
