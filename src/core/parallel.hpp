#pragma once
/// \file Deterministic parallel helpers: results never depend on the thread count.
#include <cstddef>
#include <vector>

namespace crushlab {

/// Sets the number of OpenMP threads for the following parallel loops (0: all cores).
void set_thread_count(int threads);
/// The number of threads parallel loops will use.
int thread_count();

/// Loops over fewer items than this run on the calling thread alone (a parallel region costs more than
/// it saves there). Serial and parallel give the same bits: each item is independent.
inline constexpr std::size_t kParallelMin = 512;

/// Fixed block size of every reduction that steers a run. Partial sums are formed per block of this
/// many items (in any thread) and combined in block order, so the sum is bitwise the same for any
/// number of threads.
inline constexpr std::size_t kReductionBlock = 2048;

/// Sum of f(i) for i in [0, n), reduced in fixed blocks combined in block order.
template <class F>
double deterministic_sum(std::size_t n, F&& f) {
    const std::size_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
    std::vector<double> partial(blocks, 0.0);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t b = 0; b < blocks; ++b) {
        double s = 0.0;
        const std::size_t end = (b + 1) * kReductionBlock < n ? (b + 1) * kReductionBlock : n;
        for (std::size_t i = b * kReductionBlock; i < end; ++i) s += f(i);
        partial[b] = s;
    }
    double total = 0.0;
    for (double p : partial) total += p;
    return total;
}

}  // namespace crushlab
