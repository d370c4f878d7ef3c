#pragma once
// Deterministic parallel reductions: partial sums over fixed-size blocks (independent of
// the thread count), then the blocks summed in order. Same bits for 1 or N threads.
#include <cstddef>
#include <vector>

namespace talus {

inline constexpr std::size_t kSumBlock = 4096;

template <class T, class F>
T det_sum(std::size_t n, F&& term, T zero = T{}) {
  const std::size_t nb = (n + kSumBlock - 1) / kSumBlock;
  std::vector<T> part(nb, zero);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nb; ++b) {
    T s = zero;
    const std::size_t end = std::min(n, (b + 1) * kSumBlock);
    for (std::size_t i = b * kSumBlock; i < end; ++i) s += term(i);
    part[b] = s;
  }
  T total = zero;
  for (const T& p : part) total += p;
  return total;
}

}  // namespace talus
