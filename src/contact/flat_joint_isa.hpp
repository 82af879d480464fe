#pragma once
/// \file Which instruction set the intact-joint kernel (flat_joint_intact_steps, flat_joint.hpp) runs on.
namespace crushlab {

/// The instruction sets the intact-joint kernel is compiled for (x86-64 levels; Base elsewhere). Every
/// instance gives the same bits; the widest the CPU has is used.
enum class KernelIsa : int { Base = 0, X86_64_V3 = 3, X86_64_V4 = 4 };
/// The instance flat_joint_intact_steps uses now.
KernelIsa flat_joint_intact_isa();
/// Makes flat_joint_intact_steps use `isa` from now on (for tests and benchmarks, set between runs, never
/// while one is stepping); false, and no change, if this CPU or build has no such instance.
bool set_flat_joint_intact_isa(KernelIsa isa);
/// "base", "v3" or "v4".
const char* isa_name(KernelIsa isa);

}  // namespace crushlab
