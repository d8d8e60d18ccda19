// Benchmark of the GRF methods: speed against accuracy, and the acceptance timings (issue 4).
//   build/bin/bench_grf [OUT_DIR] [--full]
// Points: Poisson at the density of a saturated RSA wall (0.3 per r_max²); covariance exponential
// ℓ = 5 r_max (the roughest family: the fast method's hardest case). For n = 10² … 10⁴ (exact up to
// 5000, 10⁴ too with --full) it times set-up + one realisation of
//   exact: Cholesky (models/grf_exact.h); accuracy = max |L Lᵀ - C| over 2000 probe pairs (+ jitter);
//   fast:  circulant embedding at h = ℓ/2, ℓ/4, ℓ/8, ℓ/16 (models/grf_fft.h); accuracy = its stated
//          error (largest |Cov_interp - C| over probe pairs at lags 0.25h … 3ℓ, + clipping bound).
// Then the two acceptance timings: exact on 5000 points (goal <= 10 s) and fast on 10⁶ points at
// h = ℓ/4 (goal <= 2 s), with a machine baseline in the same run (a 1000 x 1000 GEMM) so that the
// numbers can be compared across machines as ratios. On the same 10⁶-point generator it also times
// a field by sample() (one half-spectrum complex-to-real transform) against a field by sample_pair()
// (one full complex transform gives two), 4 of each, alternated, as ratios: against a pair's field,
// and against a pair used for one field (what sample() cost before the half-spectrum transform).
// Writes OUT_DIR/bench_grf.csv, .gp, .png, .json.
#include <omp.h>

#include <Eigen/Dense>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "models/grf_covariance.h"
#include "models/grf_exact.h"
#include "models/grf_fft.h"
#include "src/atomic_file.h"
#include "src/json_summary.h"
#include "src/rng.h"

using namespace granforce;

namespace {

double seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

WallForceField poisson(long n, std::uint64_t seed) {
  const double l = std::sqrt(static_cast<double>(n) / 0.3);
  WallForceField w;
  w.wall = {l, l, 1.0};
  w.positions.resize(2, n);
  Rng rng = make_stream(seed, 0);
  for (long i = 0; i < n; ++i) {
    w.positions(0, i) = l * uniform01(rng);
    w.positions(1, i) = l * uniform01(rng);
  }
  return w;
}

struct Row {
  std::string method;
  long n;
  double spacing, seconds, error;
};

}  // namespace

int main(int argc, char** argv) {
  std::string out = "bench-grf-out";
  bool full = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--full")
      full = true;
    else
      out = a;
  }
  ensure_directory(out);
  CovarianceSpec spec;
  spec.length = 5.0;
  const auto cov = make_covariance(spec);
  std::vector<Row> rows;
  Eigen::VectorXd sink;
  std::vector<long> sizes = {100, 300, 1000, 3000, 5000, 10000};
  for (long n : sizes) {
    const auto w = poisson(n, static_cast<std::uint64_t>(n));
    if (n <= 5000 || full) {
      double err = 0;
      const double t = seconds([&] {
        const ExactGrf g(w.positions, *cov);
        Rng rng = make_stream(1, 0);
        sink = g.sample(rng);
        err = g.reconstruction_error() + g.jitter();
      });
      rows.push_back({"exact", n, 0, t, err});
      std::fprintf(stderr, "exact  n=%6ld            %8.3f s  error %.3g\n", n, t, err);
    }
    for (double div : {2.0, 4.0, 8.0, 16.0}) {
      FftGrfOptions o;
      o.spacing = spec.length / div;
      double err = 0;
      const double t = seconds([&] {
        const FftGrf g(w.wall, w.positions, *cov, o);
        Rng rng = make_stream(1, 0);
        sink = g.sample(rng);
        err = g.stated_error();
      });
      rows.push_back({"fast", n, o.spacing, t, err});
      std::fprintf(stderr, "fast   n=%6ld h=%6.4f   %8.3f s  error %.3g\n", n, o.spacing, t, err);
    }
  }
  // Machine baseline: one 1000 x 1000 double GEMM (2 GFLOP).
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(1000, 1000), b = Eigen::MatrixXd::Random(1000, 1000), c;
  const double t_gemm = seconds([&] { c.noalias() = a * b; });
  // Acceptance timings.
  const auto w5000 = poisson(5000, 5000);
  double t_exact5000 = 0;
  {
    t_exact5000 = seconds([&] {
      const ExactGrf g(w5000.positions, *cov);
      Rng rng = make_stream(2, 0);
      sink = g.sample(rng);
    });
  }
  const auto w1e6 = poisson(1000000, 77);
  FftGrfOptions o6;
  o6.spacing = spec.length / 4;
  double t_fast_setup = 0, t_fast_sample = 0, err_fast = 0, t_single = 0, t_pair = 0;
  int torus = 0;
  {
    std::unique_ptr<FftGrf> g;
    t_fast_setup = seconds([&] { g = std::make_unique<FftGrf>(w1e6.wall, w1e6.positions, *cov, o6); });
    Rng rng = make_stream(3, 0);
    t_fast_sample = seconds([&] { sink = g->sample(rng); });
    err_fast = g->stated_error();
    torus = g->torus_x();
    for (int k = 0; k < 4; ++k) {
      t_single += seconds([&] { sink = g->sample(rng); });
      t_pair += seconds([&] { sink = g->sample_pair(rng).first; });
    }
    t_single /= 4;      // per field
    t_pair /= 4 * 2.0;  // per field: a pair is two
  }
  std::fprintf(stderr,
               "fast 1e6 points, per field: sample() %.3f s, sample_pair() %.3f s (both halves used; ratio %.2f), "
               "one half of a pair %.3f s (ratio %.2f)\n",
               t_single, t_pair, t_single / t_pair, 2 * t_pair, t_single / (2 * t_pair));
  std::fprintf(
      stderr,
      "baseline GEMM 1000^3: %.3f s\nexact 5000 points: %.3f s (goal <= 10 s; %.1f GEMMs)\n"
      "fast 1e6 points, h = l/4, torus %d^2: set-up %.3f s + sample %.3f s = %.3f s (goal <= 2 s; %.1f GEMMs), "
      "stated error %.3g\n",
      t_gemm, t_exact5000, t_exact5000 / t_gemm, torus, t_fast_setup, t_fast_sample, t_fast_setup + t_fast_sample,
      (t_fast_setup + t_fast_sample) / t_gemm, err_fast);

  write_atomically(out + "/bench_grf.csv", [&](std::ostream& s) {
    s << "# exponential covariance l = 5 r_max, Poisson points at 0.3 per r_max^2, threads = " << omp_get_max_threads()
      << "\nmethod,n,spacing,seconds,cov_error\n";
    for (const auto& r : rows)
      s << r.method << ',' << r.n << ',' << r.spacing << ',' << r.seconds << ',' << r.error << '\n';
  });
  // gnuplot data: one block per series (exact; fast at each spacing), for `index`.
  write_atomically(out + "/bench_grf.dat", [&](std::ostream& s) {
    for (const std::string method : {"exact", "fast"})
      for (double div : method == std::string("exact") ? std::vector<double>{0.0} : std::vector<double>{2, 4, 8, 16}) {
        s << "# " << method << " spacing l/" << div << "\n";
        for (const auto& r : rows)
          if (r.method == method && (method == "exact" || std::abs(r.spacing - spec.length / div) < 1e-12))
            s << r.seconds << ' ' << std::max(r.error, 1e-17) << ' ' << r.n << '\n';
        s << "\n\n";
      }
  });
  write_atomically(out + "/bench_grf.gp", [&](std::ostream& s) {
    s << "set terminal pngcairo size 900,650 noenhanced\nset output 'bench_grf.png'\nset logscale xy\n"
         "set xlabel 'time for set-up + one realisation [s]'\nset ylabel 'max |Cov - C| (covariance error)'\n"
         "set title 'GRF speed vs accuracy: exponential l = 5 r_max, n = 100 ... 10^4 points (labels: n)'\n"
         "set key outside right\nset grid\n"
         "plot 'bench_grf.dat' index 0 u 1:2 w lp pt 7 t 'exact (Cholesky)', \\\n"
         "     '' index 0 u 1:2:3 w labels offset 0,1 font ',8' notitle, \\\n"
         "     '' index 1 u 1:2 w lp pt 5 t 'fast h = l/2', '' index 2 u 1:2 w lp pt 5 t 'fast h = l/4', \\\n"
         "     '' index 3 u 1:2 w lp pt 5 t 'fast h = l/8', '' index 4 u 1:2 w lp pt 5 t 'fast h = l/16', \\\n"
         "     '' index 4 u 1:2:3 w labels offset 0,-1 font ',8' notitle\n";
  });
  Json j = summary_head("bench_grf");
  j["threads"] = omp_get_max_threads();
  j["baseline_gemm_1000_s"] = t_gemm;
  j["exact_5000_s"] = t_exact5000;
  j["fast_1e6_setup_s"] = t_fast_setup;
  j["fast_1e6_sample_s"] = t_fast_sample;
  j["fast_1e6_torus"] = torus;
  j["fast_1e6_stated_error"] = err_fast;
  j["fast_1e6_field_by_sample_s"] = t_single;
  j["fast_1e6_field_by_pair_s"] = t_pair;
  j["fast_1e6_sample_over_pair_per_field"] = t_single / t_pair;
  j["fast_1e6_sample_over_half_pair"] = t_single / (2 * t_pair);
  Json jr = Json::array();
  for (const auto& r : rows)
    jr.push_back(
        {{"method", r.method}, {"n", r.n}, {"spacing", r.spacing}, {"seconds", r.seconds}, {"cov_error", r.error}});
  j["rows"] = jr;
  write_json(out + "/bench_grf.json", j);
  const std::string cmd = "cd '" + out + "' && gnuplot bench_grf.gp";
  if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "bench_grf: gnuplot failed; data in %s\n", out.c_str());
  return 0;
}
