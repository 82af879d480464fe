// The integration kernel (integrate_kernel.hpp). Its body is integrate_kernel.inl, compiled here once per
// instruction set by core/simd_instances.inl; core/kernel_isa.hpp picks the instance.
#include "engine/integrate_kernel.hpp"

#include <cstdint>

#include "core/kernel_isa.hpp"

#define CRUSHLAB_KERNEL_BODY "engine/integrate_kernel.inl"
#define CRUSHLAB_KERNEL_NS integrate
#include "core/simd_instances.inl"

namespace crushlab {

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
