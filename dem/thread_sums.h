// Global sums over particles in a fixed order: particles in blocks of kBlock slots, each block
// summed in slot order (blocks spread over the threads), then the block sums added in block order.
// The bytes of every sum, and so of every run, are the same for any thread count (the Engine's
// force sums are fixed by the neighbour list likewise; see dem/contact_loop.h).
//
// Why fixed blocks rather than one partial per thread: a per-thread partial depends on where the
// static schedule splits the particles, so 1 and 2 threads gave different FIRE step counts
// (issue 11: 15 950 against 18 800 steps at N = 20 000).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace granforce::dem {

class ThreadSums {
 public:
  static constexpr int kBlock = 2048;  // slots per block: a fixed constant, never the thread count

  explicit ThreadSums(int threads) : threads_(threads) {}
  int threads() const { return threads_; }
  // body(i, acc) adds particle i's terms into acc[0..K); returns the K sums.
  template <int K, class Body>
  std::array<double, K> sum(int n, Body&& body) {
    return sum_ranges<K>(n, [&](int i0, int i1, double* out) {
      double acc[K] = {};
      for (int i = i0; i < i1; ++i) body(i, acc);
      for (int q = 0; q < K; ++q) out[q] = acc[q];
    });
  }
  // body(i0, i1, out) writes the K sums of the block of particles [i0, i1) into out[0..K), in an
  // order of its own that depends on nothing but the block (sums it leaves alone are 0). Returns
  // the K sums over the blocks, added in block order. Blocks start at multiples of kBlock.
  template <int K, class Body>
  std::array<double, K> sum_ranges(int n, Body&& body) {
    constexpr int stride = (K + 7) / 8 * 8;  // whole 64-byte rows per block
    const int blocks = (n + kBlock - 1) / kBlock;
    buf_.resize(static_cast<std::size_t>(std::max(blocks, 1)) * stride);
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int b = 0; b < blocks; ++b) {
      double* out = &buf_[static_cast<std::size_t>(b) * stride];
      std::fill_n(out, K, 0.0);
      body(b * kBlock, std::min(n, (b + 1) * kBlock), out);
    }
    std::array<double, K> s{};
    for (int b = 0; b < blocks; ++b)
      for (int q = 0; q < K; ++q) s[q] += buf_[static_cast<std::size_t>(b) * stride + q];
    return s;
  }

 private:
  int threads_;
  std::vector<double> buf_;
};

}  // namespace granforce::dem
