// SPDX-License-Identifier: MIT
// Parallel loops over index ranges. OpenMP when enabled (LESDEM_HAS_OPENMP), serial
// otherwise. The partition is static and contiguous, and reductions combine per-thread
// partials in thread order, so results are bit-identical for a given thread count.
// The label names the loop (as Cabana labels regions), for profilers and timers.
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>
#include <utility>
#include <vector>

#if defined(LESDEM_HAS_OPENMP)
#include <omp.h>
#endif

namespace lesdem {

/// Number of threads loops will use.
inline int max_threads() {
#if defined(LESDEM_HAS_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

/// Sets the thread count for later loops (ignored without OpenMP). n >= 1.
inline void set_threads(int n) {
#if defined(LESDEM_HAS_OPENMP)
  if (n >= 1) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

/// Contiguous block [begin, end) of thread t out of nt over [0, n): the one partition
/// used everywhere, so any per-thread buffer reduced in thread order is deterministic.
inline std::pair<std::ptrdiff_t, std::ptrdiff_t> static_block(std::ptrdiff_t n, int t, int nt) {
  const std::ptrdiff_t q = n / nt, r = n % nt;
  const std::ptrdiff_t b = t * q + std::min<std::ptrdiff_t>(t, r);
  return {b, b + q + (t < r ? 1 : 0)};
}

/// Calls kernel(i) for every i in [begin, end), split statically across threads.
template <class Kernel>
void parallel_for(std::string_view label, std::ptrdiff_t begin, std::ptrdiff_t end,
                  Kernel&& kernel) {
  (void)label;
  if (end <= begin) return;
#if defined(LESDEM_HAS_OPENMP)
  const std::ptrdiff_t n = end - begin;
  if (n > 1 && omp_get_max_threads() > 1 && !omp_in_parallel()) {
#pragma omp parallel
    {
      const auto [b, e] = static_block(n, omp_get_thread_num(), omp_get_num_threads());
      for (std::ptrdiff_t i = begin + b; i < begin + e; ++i) kernel(i);
    }
    return;
  }
#endif
  for (std::ptrdiff_t i = begin; i < end; ++i) kernel(i);
}

/// Calls kernel(thread, b, e) once per thread with its contiguous block [b, e) of
/// [begin, end): for kernels that keep per-thread scratch buffers. Returns the number of
/// threads that ran (buffers 0..n-1 hold results, to be combined in that order).
template <class Kernel>
int parallel_blocks(std::string_view label, std::ptrdiff_t begin, std::ptrdiff_t end,
                    Kernel&& kernel) {
  (void)label;
#if defined(LESDEM_HAS_OPENMP)
  if (!omp_in_parallel() && omp_get_max_threads() > 1) {
    int used = 1;
#pragma omp parallel
    {
      const int nt = omp_get_num_threads(), t = omp_get_thread_num();
      if (t == 0) used = nt;
      const auto [b, e] = static_block(end - begin, t, nt);
      kernel(t, begin + b, begin + e);
    }
    return used;
  }
#endif
  kernel(0, begin, end);
  return 1;
}

/// Deterministic reduction: sum over [begin, end) of kernel(i), combined in thread order.
/// The result depends on the thread count (floating-point association), never on timing.
template <class T, class Kernel, class Combine = std::plus<T>>
T parallel_reduce(std::string_view label, std::ptrdiff_t begin, std::ptrdiff_t end, T init,
                  Kernel&& kernel, Combine combine = {}) {
  const int nt = std::max(1, max_threads());
  auto reduce_into = [&](T* partial) {
    const int used = parallel_blocks(label, begin, end, [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
      T acc = init;
      for (std::ptrdiff_t i = b; i < e; ++i) acc = combine(acc, kernel(i));
      partial[t] = acc;
    });
    T total = init;
    for (int t = 0; t < used; ++t) total = combine(total, partial[t]);
    return total;
  };
  // Partials on the stack for up to 64 threads: the DEM reduces several times per step, and
  // a heap allocation per call showed in its profile.
  constexpr int stack_threads = 64;
  if (nt <= stack_threads) {
    std::array<T, stack_threads> partial;
    return reduce_into(partial.data());
  }
  std::vector<T> partial(static_cast<std::size_t>(nt), init);
  return reduce_into(partial.data());
}

/// Maximum over [begin, end) of kernel(i) (exact, so thread count does not matter).
template <class T, class Kernel>
T parallel_max(std::string_view label, std::ptrdiff_t begin, std::ptrdiff_t end, T init,
               Kernel&& kernel) {
  return parallel_reduce<T>(label, begin, end, init, std::forward<Kernel>(kernel),
                            [](T a, T b) { return a < b ? b : a; });
}

}  // namespace lesdem
