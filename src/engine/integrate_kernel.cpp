// The integration kernel (integrate_kernel.hpp). Its body is integrate_kernel.inl, compiled here once per
// instruction set as the intact-joint kernel is (flat_joint_intact.cpp); core/kernel_isa.hpp picks the
// instance.
#include "engine/integrate_kernel.hpp"

#include <cstdint>

#include "core/kernel_isa.hpp"

#define CRUSHLAB_LANE inline __attribute__((always_inline))

#pragma GCC diagnostic ignored "-Wpsabi"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(CRUSHLAB_NO_CLONES)
#define CRUSHLAB_MULTI_ISA 1
#endif

namespace crushlab {

#ifdef CRUSHLAB_MULTI_ISA
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
namespace integrate_v4 {
#define CRUSHLAB_LANES 8  // one AVX-512 register
#include "core/simd_lanes.inl"
#include "engine/integrate_kernel.inl"
}  // namespace integrate_v4
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
namespace integrate_v3 {
#undef CRUSHLAB_LANES
#define CRUSHLAB_LANES 4  // one AVX2 register
#include "core/simd_lanes.inl"
#include "engine/integrate_kernel.inl"
}  // namespace integrate_v3
#pragma GCC pop_options
#endif
namespace integrate_base {
#undef CRUSHLAB_LANES
#define CRUSHLAB_LANES 2  // one SSE2 register
#include "core/simd_lanes.inl"
#include "engine/integrate_kernel.inl"
}  // namespace integrate_base

void integrate_balls(BallStore& b, std::size_t first, double dt, double alpha, const Vec3& gravity) {
    switch (simd_kernel_isa()) {
#ifdef CRUSHLAB_MULTI_ISA
        case KernelIsa::X86_64_V4: return integrate_v4::integrate_steps(b, first, dt, alpha, gravity);
        case KernelIsa::X86_64_V3: return integrate_v3::integrate_steps(b, first, dt, alpha, gravity);
#endif
        default: return integrate_base::integrate_steps(b, first, dt, alpha, gravity);
    }
}

}  // namespace crushlab
