// Global sums over particles, taken per thread and then added in thread order: the same bytes for
// a fixed thread count (the Engine's force sums do not depend on it; see dem/contact_loop.h).
#pragma once

#include <omp.h>

#include <array>
#include <cstddef>
#include <vector>

namespace granforce::dem {

class ThreadSums {
 public:
  explicit ThreadSums(int threads) : threads_(threads), buf_(static_cast<std::size_t>(threads) * kStride) {}
  int threads() const { return threads_; }
  // body(i, acc) adds particle i's terms into acc[0..K); returns the K sums.
  template <int K, class Body>
  std::array<double, K> sum(int n, Body&& body) {
    static_assert(K <= kStride);
#pragma omp parallel num_threads(threads_)
    {
      double acc[K] = {};
#pragma omp for schedule(static)
      for (int i = 0; i < n; ++i) body(i, acc);
      double* out = &buf_[static_cast<std::size_t>(omp_get_thread_num()) * kStride];
      for (int q = 0; q < K; ++q) out[q] = acc[q];
    }
    std::array<double, K> s{};
    for (int t = 0; t < threads_; ++t)
      for (int q = 0; q < K; ++q) s[q] += buf_[static_cast<std::size_t>(t) * kStride + q];
    return s;
  }

 private:
  static constexpr int kStride = 16;  // at most 16 sums; a 128-byte row per thread against false sharing
  int threads_;
  std::vector<double> buf_;
};

}  // namespace granforce::dem
