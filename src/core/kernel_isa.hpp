#pragma once
/// \file Which instruction set the SIMD kernels run on: the intact-joint kernel (flat_joint_intact_steps,
/// flat_joint.hpp) and the linear-contact kernel (linear_contact_steps, linear_kernel.hpp), each compiled
/// once per instruction set. Every instance gives the same bits; the widest the CPU has is used.
namespace crushlab {

/// The instruction sets the kernels are compiled for (x86-64 levels; Base elsewhere).
enum class KernelIsa : int { Base = 0, X86_64_V3 = 3, X86_64_V4 = 4 };
/// The widest instance this CPU and build can run.
KernelIsa widest_kernel_isa();
/// The instance the kernels use now.
KernelIsa simd_kernel_isa();
/// Makes the kernels use `isa` from now on (for tests and benchmarks, set between runs, never while one
/// is stepping); false, and no change, if this CPU or build has no such instance.
bool set_simd_kernel_isa(KernelIsa isa);
/// "base", "v3" or "v4".
const char* isa_name(KernelIsa isa);

}  // namespace crushlab
