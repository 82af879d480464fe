// Compiles one SIMD kernel body once per instruction set. The including file defines CRUSHLAB_KERNEL_BODY
// (the body's path, a string) and CRUSHLAB_KERNEL_NS (a name), includes what the body needs, and then
// this file, outside any namespace. It yields crushlab::<NS>_v4 (one AVX-512 register of 8 lanes) and
// <NS>_v3 (one AVX2 register of 4) where GCC builds for x86-64, and always <NS>_base (one SSE2 register
// of 2), each with core/simd_lanes.inl and the body compiled under its own `#pragma GCC target` — not with
// target_clones, which lowers the vector comparisons for the base ISA before cloning. Without contraction
// every instance rounds alike: the choice (core/kernel_isa.hpp) changes no bits. CRUSHLAB_MULTI_ISA tells
// the including file whether the two wide instances exist.

#ifndef CRUSHLAB_LANE
#define CRUSHLAB_LANE inline __attribute__((always_inline))
#endif
#define CRUSHLAB_PASTE2(a, b) a##b
#define CRUSHLAB_PASTE(a, b) CRUSHLAB_PASTE2(a, b)

// The lane helpers pass GCC vectors by value inside the including file only; their ABI does not matter.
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
namespace CRUSHLAB_PASTE(CRUSHLAB_KERNEL_NS, _v4) {
#undef CRUSHLAB_LANES
#define CRUSHLAB_LANES 8
#include "core/simd_lanes.inl"
#include CRUSHLAB_KERNEL_BODY
}  // namespace
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
namespace CRUSHLAB_PASTE(CRUSHLAB_KERNEL_NS, _v3) {
#undef CRUSHLAB_LANES
#define CRUSHLAB_LANES 4
#include "core/simd_lanes.inl"
#include CRUSHLAB_KERNEL_BODY
}  // namespace
#pragma GCC pop_options
#endif
namespace CRUSHLAB_PASTE(CRUSHLAB_KERNEL_NS, _base) {
#undef CRUSHLAB_LANES
#define CRUSHLAB_LANES 2
#include "core/simd_lanes.inl"
#include CRUSHLAB_KERNEL_BODY
}  // namespace

}  // namespace crushlab
