#include "models/null_ensembles.h"

#include <algorithm>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <cstdio>
#include <set>

#include "models/grf_exact.h"
#include "models/grf_fft.h"
#include "models/grf_match.h"
#include "models/marginal_transform.h"
#include "src/correlation.h"
#include "src/errors.h"
#include "src/text.h"

namespace granforce {
namespace {

constexpr Eigen::Index kExactLimit = 4000;  // contacts per wall up to which the GRF is always exact
constexpr Eigen::Index kExactMax = 6000;    // ... and beyond which never (its factor is n² doubles: 288 MB)

// Exact (Cholesky) or circulant embedding for a wall of n contacts between kExactLimit and
// kExactMax: whichever costs fewer flops for `realisations` fields. Exact: n³/3 once, then n² per
// field. FFT: about 5 M log₂ M per field on a torus of M nodes of spacing resolution/8 (the FftGrf
// default) over the wall. Why: a periodic slab's wall of 4300 contacts with an oscillating C(r)
// (λ = 0.5 r_max, resolution 0.25) needs a 3360² torus, 2 s per field: 200 interval fields took
// 800 CPU-s against 10 for the exact field.
bool exact_is_cheaper(const WallForceField& field, const IsotropicCovariance& cov, int realisations) {
  const double n = static_cast<double>(field.size());
  if (field.size() <= kExactLimit) return true;
  if (field.size() > kExactMax) return false;
  const double h = cov.resolution_length() / 8;
  const double pad = field.wall.periodic ? 0.0 : cov.range() / h;  // a periodic wall's torus is its period
  const double m = (field.wall.lx / h + pad) * (field.wall.ly / h + pad);
  return n * n * n / 3 + realisations * n * n < realisations * 5 * m * std::log2(std::max(m, 2.0));
}
constexpr int kTypicalRealisations = 200;  // the interval's default; the choice only sets the speed

Eigen::VectorXd pooled_forces(const std::vector<WallForceField>& walls) {
  Eigen::Index n = 0;
  for (const auto& w : walls) n += w.size();
  Eigen::VectorXd all(n);
  Eigen::Index at = 0;
  for (const auto& w : walls) {
    all.segment(at, w.size()) = w.forces;
    at += w.size();
  }
  return all;
}

void require_forces(const std::vector<WallForceField>& walls, const std::string& who) {
  for (size_t w = 0; w < walls.size(); ++w)
    if (!(walls[w].forces.sum() > 0))
      throw InputError("--null " + who + ": input " + std::to_string(w + 1) + " has no forces to resample");
}

class ShuffleEnsemble final : public ForceEnsemble {
 public:
  explicit ShuffleEnsemble(const std::vector<WallForceField>& walls) {
    require_forces(walls, "shuffle");
    for (const auto& w : walls) forces_.push_back(w.forces);
  }
  std::string name() const override { return "shuffle"; }
  std::string description() const override { return "shuffle: each wall's own forces, randomly permuted"; }
  std::vector<Eigen::VectorXd> draw(Rng& rng) const override {
    std::vector<Eigen::VectorXd> out = forces_;
    for (auto& f : out)
      for (Eigen::Index i = f.size() - 1; i > 0; --i) {
        boost::random::uniform_int_distribution<Eigen::Index> pick(0, i);
        std::swap(f[i], f[pick(rng)]);
      }
    return out;
  }

 private:
  std::vector<Eigen::VectorXd> forces_;
};

// iid from the pooled empirical marginal, optionally scaled to each wall's own total.
class IidEnsemble final : public ForceEnsemble {
 public:
  IidEnsemble(const std::vector<WallForceField>& walls, bool fixed_sum)
      : marginal_(pooled_forces(walls), "the inputs' pooled forces"), fixed_sum_(fixed_sum) {
    require_forces(walls, fixed_sum ? "fixed-sum" : "iid");
    for (const auto& w : walls) {
      sizes_.push_back(w.size());
      totals_.push_back(w.forces.sum());
    }
  }
  std::string name() const override { return fixed_sum_ ? "fixed-sum" : "iid"; }
  std::string description() const override {
    return fixed_sum_ ? "fixed-sum: iid from the pooled empirical marginal, scaled to each wall's total"
                      : "iid: independent draws from the pooled empirical marginal";
  }
  std::vector<Eigen::VectorXd> draw(Rng& rng) const override {
    std::vector<Eigen::VectorXd> out;
    for (size_t w = 0; w < sizes_.size(); ++w) {
      Eigen::VectorXd f(sizes_[w]);
      for (Eigen::Index i = 0; i < f.size(); ++i) f[i] = marginal_.sample(rng);
      if (fixed_sum_) {
        const double drawn = f.sum();
        if (!(drawn > 0)) throw NumericalError("--null fixed-sum: the iid draws of a wall sum to zero");
        f *= totals_[w] / drawn;
      }
      out.push_back(std::move(f));
    }
    return out;
  }

 private:
  EmpiricalPdf marginal_;
  bool fixed_sum_;
  std::vector<Eigen::Index> sizes_;
  std::vector<double> totals_;
};

// One wall of the Gaussian copula: the fitted Gaussian-level covariance (or none) and the map.
struct CopulaWall {
  std::shared_ptr<const GaussianMarginalMap> map;
  std::shared_ptr<const IsotropicCovariance> cov;  // null: no correlation (iid through the map)
  std::unique_ptr<ExactGrf> exact;
  std::unique_ptr<FftGrf> fast;
  Eigen::Index size = 0;
  std::string fit;
  std::string method;  // how its field is drawn, for the description
};

// Is there spatial correlation to model? T = Σ_walls Σ_{r < 5 r_max} pairs_k ρ̂_k² (a portmanteau
// of the correlogram, bins of 0.5 r_max) against 99 shuffles of every wall (a permutation test,
// so the delta-method errors of C(r), which overlapping centres make too small, play no part).
// Correlated when T exceeds every shuffle's: p = 0.01. Why a test first: a fit to an iid wall's
// noisy C(r) always finds some amplitude, and that spurious correlation distorts the interval
// (coverage of t with independent cells fell to 88 % in 60 repetitions); model no more than the data show.
double correlogram_statistic(const std::vector<WallForceField>& walls) {
  CorrelationOptions co;
  co.corr_bin = 0.5;
  co.r_max_cells = 0;
  co.with_stderr = false;
  double t = 0;
  for (const auto& w : walls) {
    const double mu = w.forces.mean(), var = (w.forces.array() - mu).square().mean();
    if (!(var > 0)) continue;
    // 5 r_max, or half the period of a small periodic wall.
    co.corr_max = w.wall.periodic ? std::min(5.0, 0.5 * std::min(w.wall.lx, w.wall.ly) / w.wall.r_max) : 5.0;
    if (!(co.corr_max > co.corr_bin)) continue;
    for (const auto& b : correlation_function({w}, co))
      if (b.pairs > 0 && std::isfinite(b.c)) t += static_cast<double>(b.pairs) * std::pow((b.c - 1) * mu * mu / var, 2);
  }
  return t;
}

double correlation_p_value(const std::vector<WallForceField>& walls) {
  const double observed = correlogram_statistic(walls);
  constexpr int kShuffles = 99;
  int above = 0;
  Rng rng = make_stream(0x636f7272ULL, 0);  // fixed: the model is a function of the walls alone
  std::vector<WallForceField> shuffled = walls;
  for (int k = 0; k < kShuffles; ++k) {
    for (auto& w : shuffled)
      for (Eigen::Index i = w.size() - 1; i > 0; --i) {
        boost::random::uniform_int_distribution<Eigen::Index> pick(0, i);
        std::swap(w.forces[i], w.forces[pick(rng)]);
      }
    above += correlogram_statistic(shuffled) >= observed;
  }
  return (1.0 + above) / (kShuffles + 1.0);
}

class CopulaEnsemble final : public ForceEnsemble {
 public:
  explicit CopulaEnsemble(const std::vector<WallForceField>& walls) {
    require_forces(walls, "grf");
    p_correlation_ = correlation_p_value(walls);
    const bool any = p_correlation_ <= 0.01;
    int correlated = 0;
    for (size_t w = 0; w < walls.size(); ++w) {
      const auto& field = walls[w];
      auto cw = std::make_unique<CopulaWall>();
      cw->size = field.size();
      cw->map = std::make_shared<GaussianMarginalMap>(
          std::make_shared<EmpiricalPdf>(field.forces, "input " + std::to_string(w + 1) + "'s forces"));
      CorrelationOptions co;
      co.corr_bin = 0.5;
      co.corr_max = std::clamp(0.5 * std::min(field.wall.lx, field.wall.ly) / field.wall.r_max, 2.0, 10.0);
      co.r_max_cells = 0;
      try {
        if (any)
          cw->cov = matched_covariance(field, co, "input " + std::to_string(w + 1), "auto", nullptr, cw->map.get());
      } catch (const InputError&) {
        cw->cov = nullptr;  // amplitude 0: nothing to correlate
      }
      if (cw->cov) {
        ++correlated;
        const std::string where = field.wall.periodic ? ", minimum-image" : "";
        try {
          if (exact_is_cheaper(field, *cw->cov, kTypicalRealisations)) {
            cw->exact = std::make_unique<ExactGrf>(field.positions, *cw->cov, field.wall);
            cw->method = "exact" + where;
          } else {
            cw->fast = std::make_unique<FftGrf>(field.wall, field.positions, *cw->cov);
            cw->method = "FFT " + std::to_string(cw->fast->torus_x()) + " x " + std::to_string(cw->fast->torus_y()) +
                         (field.wall.periodic ? " periodic torus" : " torus") +
                         ", covariance error <= " + display(cw->fast->stated_error() / cw->cov->operator()(0.0), 2) +
                         " C(0)";
          }
        } catch (const NumericalError& e) {
          if (!field.wall.periodic) throw;
          throw NumericalError("input " + std::to_string(w + 1) + ": periodic wall " + display(field.wall.lx, 6) +
                               " x " + display(field.wall.ly, 6) + " is too small for its fitted C(r) (range " +
                               display(cw->cov->range(), 3) + "): with minimum-image distances the covariance is " +
                               "not positive definite (" + e.what() + ")");
        }
      }
      walls_.push_back(std::move(cw));
    }
    correlated_ = correlated;
  }
  std::string name() const override { return "grf"; }
  std::string description() const override {
    const std::string p = fixed(p_correlation_, 2);
    // How each correlated wall's field is drawn: once if every wall's way is the same.
    std::string how;
    bool same = true;
    for (size_t w = 0; w < walls_.size(); ++w) {
      if (walls_[w]->method.empty()) continue;
      how += "; input " + std::to_string(w + 1) + ": " + walls_[w]->method;
      same = same && walls_[w]->method == walls_.front()->method;
    }
    if (same && correlated_ > 1 && correlated_ == static_cast<int>(walls_.size()))
      how = "; every wall's field " + walls_.front()->method;
    return "grf: Gaussian copula with each wall's C(r) fitted at the Gaussian level and its empirical marginal (" +
           std::to_string(correlated_) + " of " + std::to_string(walls_.size()) +
           " walls correlated; correlogram permutation test p = " + p + how + ")";
  }
  std::vector<Eigen::VectorXd> draw(Rng& rng) const override {
    std::vector<Eigen::VectorXd> out;
    boost::random::normal_distribution<double> normal;
    for (const auto& cw : walls_) {
      Eigen::VectorXd z;
      if (cw->exact)
        z = cw->exact->sample(rng);
      else if (cw->fast)
        z = cw->fast->sample(rng);
      else {
        z.resize(cw->size);
        for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = normal(rng);
      }
      for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = cw->map->transform(z[i]);
      out.push_back(std::move(z));
    }
    return out;
  }

 private:
  std::vector<std::unique_ptr<CopulaWall>> walls_;
  int correlated_ = 0;
  double p_correlation_ = 1;
};

struct NullRow {
  const char* name;
  ForceEnsembleFactory factory;
};

const std::vector<NullRow>& table() {
  static const std::vector<NullRow> rows = {
      {"shuffle", [](const std::vector<WallForceField>& w) { return std::make_shared<const ShuffleEnsemble>(w); }},
      {"fixed-sum", [](const std::vector<WallForceField>& w) { return std::make_shared<const IidEnsemble>(w, true); }},
      {"iid", [](const std::vector<WallForceField>& w) { return std::make_shared<const IidEnsemble>(w, false); }},
      {"grf", [](const std::vector<WallForceField>& w) { return std::make_shared<const CopulaEnsemble>(w); }},
  };
  return rows;
}

}  // namespace

std::vector<std::string> null_ensemble_names() {
  std::vector<std::string> n;
  for (const auto& r : table()) n.push_back(r.name);
  return n;
}

ForceEnsembleFactory null_ensemble_factory(const std::string& name) {
  for (const auto& r : table())
    if (name == r.name) return r.factory;
  std::string known;
  for (const auto& r : table()) known += (known.empty() ? "" : ", ") + std::string(r.name);
  throw InputError("--null: unknown null model '" + name + "' (known: " + known + ")");
}

std::vector<ForceEnsembleFactory> parse_null_list(const std::string& list) {
  std::vector<ForceEnsembleFactory> out;
  std::set<std::string> seen;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    if (item.empty()) throw InputError("--null '" + list + "': empty model name");
    if (!seen.insert(item).second) throw InputError("--null '" + list + "': '" + item + "' given twice");
    out.push_back(null_ensemble_factory(item));
    start = comma + 1;
  }
  return out;
}

ForceEnsembleFactory interval_model_factory() { return null_ensemble_factory("grf"); }

}  // namespace granforce
