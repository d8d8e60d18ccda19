// The compact inverse Hessian of L-BFGS (dem/lbfgs_history.h) against closed forms: the dense
// BFGS update H <- (I - ρ s yᵀ) H (I - ρ y sᵀ) + ρ s sᵀ from H0 = γI on a 9-dimensional problem,
// the two-loop recursion (Nocedal & Wright, Algorithm 7.4) on vectors of several sum blocks, the
// secant equation H y = s for the newest pair, the limit H g = γ g for g orthogonal to every pair,
// the eviction of the oldest pair, a refused pair of negative curvature, and identical bytes for
// 1 and 2 threads.
//
// Tolerance: every check is an identity in exact arithmetic. The pairs are y = A s with A
// symmetric positive definite of condition number <= 3 (dense case) or diagonal in [1, 3], so the
// pairs' curvatures are well scaled and the rounding of H g is a few hundred ε of |H g| (k <= 8
// pairs, sums of up to 3·10⁴ terms). 1e-10 relative leaves a margin of 10⁴ and cannot fail by
// rounding; a wrong term in R, D or YᵀY moves H g by O(1) relative.
// Two checks are tighter. g·(H g) against a plain sum: 1e-12, since H is positive definite and
// well conditioned, so Σ|g_i (Hg)_i| is within a small factor of g·Hg and the rounding of either
// sum is below 1e-13 relative. The refused pair and the one-pair limits: 1e-14, since the first
// repeats the same arithmetic on the same pairs (difference 0) and the second's u and p are 0 or 1
// exactly, leaving one rounding per element.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "dem/lbfgs_history.h"

using namespace granforce::dem;

namespace {

using Vec = granforce::dem::BigVector<double>;

double dotv(const Vec& a, const Vec& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

double rel_diff(const Vec& a, const Vec& b) {
  double d = 0, r = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d += (a[i] - b[i]) * (a[i] - b[i]), r += b[i] * b[i];
  return std::sqrt(d / r);
}

Vec random_vec(std::size_t n, std::mt19937_64& rng) {
  std::normal_distribution<double> nd;
  Vec v(n);
  for (auto& x : v) x = nd(rng);
  return v;
}


// Feeds the pair (s, y) through renew() as the caller does: the move s = 1 · s, at a gradient g
// with g_old = g - y.
template <int M>
bool push(LbfgsHistory<M>& h, const Vec& g, const Vec& s, const Vec& y) {
  Vec g_old(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) g_old[i] = g[i] - y[i];
  return h.renew(g, &s, 1.0, &g_old);
}

// H v for the pairs held by h.
template <int M>
Vec product(LbfgsHistory<M>& h, const Vec& v) {
  Vec q(v.size());
  h.renew(v, nullptr, 0.0, nullptr);
  const double vq = h.apply(v, q);
  CHECK(vq == Approx(dotv(v, q)).epsilon(1e-12));
  return q;
}

// The two-loop recursion, newest pair last in S and Y, H0 = (s·y / y·y of the newest) I.
Vec two_loop(const std::vector<Vec>& S, const std::vector<Vec>& Y, const Vec& g) {
  const int k = static_cast<int>(S.size());
  Vec q = g, alpha(k);
  for (int i = k - 1; i >= 0; --i) {
    alpha[i] = dotv(S[i], q) / dotv(S[i], Y[i]);
    for (std::size_t o = 0; o < q.size(); ++o) q[o] -= alpha[i] * Y[i][o];
  }
  const double gamma = dotv(S[k - 1], Y[k - 1]) / dotv(Y[k - 1], Y[k - 1]);
  for (auto& v : q) v *= gamma;
  for (int i = 0; i < k; ++i) {
    const double beta = dotv(Y[i], q) / dotv(S[i], Y[i]);
    for (std::size_t o = 0; o < q.size(); ++o) q[o] += (alpha[i] - beta) * S[i][o];
  }
  return q;
}

}  // namespace

TEST_CASE("L-BFGS history: the compact H g equals the dense BFGS update on 9 dimensions", "[unit]") {
  std::mt19937_64 rng(7);
  const int n = 3, d = 3 * n;
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(d, d);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(d, d) * 2 + 0.1 * (B + B.transpose());  // SPD, condition < 3
  ThreadSums sums(1);
  LbfgsHistory<4> h(n, sums);
  std::vector<Vec> S, Y;
  for (int k = 0; k < 4; ++k) {
    Vec s = random_vec(d, rng), y(d);
    Eigen::Map<Eigen::VectorXd>(y.data(), d) = A * Eigen::Map<Eigen::VectorXd>(s.data(), d);
    REQUIRE(push(h, random_vec(d, rng), s, y));
    S.push_back(s), Y.push_back(y);
  }
  REQUIRE(h.stored() == 4);
  const double gamma = dotv(S[3], Y[3]) / dotv(Y[3], Y[3]);
  CHECK(h.gamma() == Approx(gamma).epsilon(1e-14));
  Eigen::MatrixXd H = gamma * Eigen::MatrixXd::Identity(d, d);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Map<const Eigen::VectorXd> s(S[k].data(), d), y(Y[k].data(), d);
    const double rho = 1 / s.dot(y);
    const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(d, d) - rho * y * s.transpose();
    H = V.transpose() * H * V + rho * s * s.transpose();
  }
  for (int t = 0; t < 3; ++t) {
    const Vec g = random_vec(d, rng);
    Vec want(d);
    Eigen::Map<Eigen::VectorXd>(want.data(), d) = H * Eigen::Map<const Eigen::VectorXd>(g.data(), d);
    CHECK(rel_diff(product(h, g), want) < 1e-10);
  }
}

TEST_CASE("L-BFGS history: secant equation, the gamma limit, eviction and a refused pair on 3 sum blocks", "[unit]") {
  std::mt19937_64 rng(11);
  const int n = 5001;  // 3 blocks of dem/thread_sums.h, the last one not a multiple of 4 long
  const std::size_t d = 3 * static_cast<std::size_t>(n);
  Vec diag(d);
  std::uniform_real_distribution<double> u(1, 3);
  for (auto& v : diag) v = u(rng);
  auto apply_a = [&](const Vec& s) {
    Vec y(d);
    for (std::size_t i = 0; i < d; ++i) y[i] = diag[i] * s[i];
    return y;
  };
  ThreadSums sums(2);
  LbfgsHistory<8> h(n, sums);
  std::vector<Vec> S, Y;
  for (int k = 0; k < 11; ++k) {  // 11 pairs into 8 slots: the 3 oldest are evicted
    const Vec s = random_vec(d, rng), y = apply_a(s);
    REQUIRE(push(h, random_vec(d, rng), s, y));
    S.push_back(s), Y.push_back(y);
    CHECK(h.stored() == std::min(k + 1, 8));
  }
  const std::vector<Vec> S8(S.end() - 8, S.end()), Y8(Y.end() - 8, Y.end());
  const Vec g = random_vec(d, rng);
  const Vec hg = product(h, g);
  CHECK(rel_diff(hg, two_loop(S8, Y8, g)) < 1e-10);
  // The secant equation of the newest pair: H y = s.
  CHECK(rel_diff(product(h, Y.back()), S.back()) < 1e-10);

  SECTION("a pair of negative curvature is refused and changes nothing") {
    Vec s = random_vec(d, rng), y = apply_a(s);
    for (auto& v : y) v = -v;
    CHECK_FALSE(push(h, g, s, y));
    CHECK(h.stored() == 8);
    CHECK(rel_diff(product(h, g), hg) < 1e-14);
  }
  SECTION("cleared, one pair: H g = γ g for g orthogonal to s and y") {
    h.clear();
    CHECK(h.stored() == 0);
    Vec s(d, 0.0), y(d, 0.0), v(d, 0.0);
    s[0] = 1, y[0] = 2, y[1] = 1;  // s·y = 2, y·y = 5: γ = 0.4
    v[5] = 3, v[d - 1] = -1;
    REQUIRE(push(h, g, s, y));
    CHECK(h.gamma() == Approx(0.4).epsilon(1e-15));
    Vec want = v;
    for (auto& x : want) x *= 0.4;
    CHECK(rel_diff(product(h, v), want) < 1e-14);
    CHECK(rel_diff(product(h, y), s) < 1e-14);
  }
}

TEST_CASE("L-BFGS history: 1 and 2 threads give the same bytes", "[unit]") {
  const int n = 7000;
  const std::size_t d = 3 * static_cast<std::size_t>(n);
  std::vector<Vec> q(2);
  for (int threads : {1, 2}) {
    std::mt19937_64 rng(3);
    ThreadSums sums(threads);
    LbfgsHistory<8> h(n, sums);
    for (int k = 0; k < 9; ++k) {
      const Vec s = random_vec(d, rng);
      Vec y = s;
      for (std::size_t i = 0; i < d; ++i) y[i] *= 1.5 + std::sin(static_cast<double>(i));
      push(h, random_vec(d, rng), s, y);
    }
    q[threads - 1] = product(h, random_vec(d, rng));
  }
  CHECK(q[0] == q[1]);
}
