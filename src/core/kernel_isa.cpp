#include "core/kernel_isa.hpp"

namespace crushlab {
namespace {

KernelIsa detect() {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(CRUSHLAB_NO_CLONES)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v4")) return KernelIsa::X86_64_V4;
    if (__builtin_cpu_supports("x86-64-v3")) return KernelIsa::X86_64_V3;
#endif
    return KernelIsa::Base;
}

KernelIsa& chosen() {
    static KernelIsa isa = widest_kernel_isa();
    return isa;
}

}  // namespace

KernelIsa widest_kernel_isa() {
    static const KernelIsa widest = detect();
    return widest;
}

KernelIsa simd_kernel_isa() { return chosen(); }

bool set_simd_kernel_isa(KernelIsa isa) {
    if (static_cast<int>(isa) > static_cast<int>(widest_kernel_isa())) return false;
    chosen() = isa;
    return true;
}

const char* isa_name(KernelIsa isa) {
    switch (isa) {
        case KernelIsa::X86_64_V4: return "v4";
        case KernelIsa::X86_64_V3: return "v3";
        default: return "base";
    }
}

}  // namespace crushlab
