// The intact-joint kernel (flat_joint.hpp): the joint step of several whole joints at once, in SIMD lanes.
// Its body is flat_joint_intact_kernel.inl, compiled here once per instruction set by
// core/simd_instances.inl; this file calls the instance core/kernel_isa.hpp picks.
#include <algorithm>
#include <cstdint>

#include "contact/flat_joint.hpp"
#include "core/kernel_isa.hpp"

#define CRUSHLAB_KERNEL_BODY "contact/flat_joint_intact_kernel.inl"
#define CRUSHLAB_KERNEL_NS intact
#include "core/simd_instances.inl"

namespace crushlab {

namespace {

using IntactKernel = std::uint32_t (*)(JointTable&, const std::uint32_t*, int, const JointBallView&, double,
                                       const FlatJointParams&, bool, std::uint8_t*, double*);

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
                                      double dt, const FlatJointParams& p, bool unbonded, std::uint8_t* delete_joint,
                                      double* slip_work) {
    return kernel_for(simd_kernel_isa())(t, joints, std::clamp(count, 1, kJointLanes), balls, dt, p, unbonded, delete_joint,
                                         slip_work);
}

}  // namespace crushlab
