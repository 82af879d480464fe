// The linear-contact kernel (linear_kernel.hpp). Its body is linear_kernel.inl, compiled here once per
// instruction set by core/simd_instances.inl; core/kernel_isa.hpp picks the instance.
#include "contact/linear_kernel.hpp"

#include <cstdint>
#include <numbers>

#include "core/kernel_isa.hpp"

#define CRUSHLAB_KERNEL_BODY "contact/linear_kernel.inl"
#define CRUSHLAB_KERNEL_NS linear
#include "core/simd_instances.inl"

namespace crushlab {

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
