// The linear-contact kernel (linear_kernel.hpp). Its body is linear_kernel.inl, compiled here once per
// instruction set as the intact-joint kernel is (flat_joint_intact.cpp); core/kernel_isa.hpp picks the
// instance.
#include "contact/linear_kernel.hpp"

#include <cstdint>
#include <numbers>

#include "core/kernel_isa.hpp"

#define CRUSHLAB_LANE inline __attribute__((always_inline))

#pragma GCC diagnostic ignored "-Wpsabi"
// GCC 12 takes a lane written into a vector (initialised or not) for a read of the whole vector.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(CRUSHLAB_NO_CLONES)
#define CRUSHLAB_MULTI_ISA 1
#endif

namespace crushlab {

#ifdef CRUSHLAB_MULTI_ISA
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
namespace linear_v4 {
#define CRUSHLAB_LANES 8  // one AVX-512 register
#include "core/simd_lanes.inl"
#include "contact/linear_kernel.inl"
}  // namespace linear_v4
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
namespace linear_v3 {
#undef CRUSHLAB_LANES
#define CRUSHLAB_LANES 4  // one AVX2 register
#include "core/simd_lanes.inl"
#include "contact/linear_kernel.inl"
}  // namespace linear_v3
#pragma GCC pop_options
#endif
namespace linear_base {
#undef CRUSHLAB_LANES
#define CRUSHLAB_LANES 2  // one SSE2 register
#include "core/simd_lanes.inl"
#include "contact/linear_kernel.inl"
}  // namespace linear_base

void linear_contact_steps(BallContacts& c, std::size_t first, const JointBallView& balls, const LinearParams& p,
                          double dt) {
    switch (simd_kernel_isa()) {
#ifdef CRUSHLAB_MULTI_ISA
        case KernelIsa::X86_64_V4: return linear_v4::linear_steps(c, first, balls, p, dt);
        case KernelIsa::X86_64_V3: return linear_v3::linear_steps(c, first, balls, p, dt);
#endif
        default: return linear_base::linear_steps(c, first, balls, p, dt);
    }
}

}  // namespace crushlab
