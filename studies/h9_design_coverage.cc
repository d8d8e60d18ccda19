// H9 design coverage: do the sensor-design intervals (`design-cell`'s R* and <n> for ±δ at
// 1-α) cover at their nominal 95 % on the walls the main job answers on?
//
// Provenance: the walls of one packing directory (--from; default the main job's periodic slab,
// `granforce dem --box 100,100,12 --periodic xy --volume-fraction 0.68 --seed S`, made into or
// reused from --cache). Their positions are kept; their forces are replaced. The world is the
// interval model itself fitted to those walls (models/null_ensembles.h "grf": a Gaussian copula
// with each wall's fitted C(r) and empirical marginal, FFT-drawn where a wall is large), so the
// check is of what the method adds to its model: the refit on every repetition's own forces, the
// log-space pivot, the grid of radii, the FFT draws. A world unlike the model is a different
// question (tests/test_interval_coverage.cc asks it for the exponents on a q-model GRF).
//
//   truth:        --truth-reps fields of the world, stream (seed + 31, k), each put through the
//                 design's point answers (no interval); the truth of an answer is the geometric
//                 mean of its values (the pivot is built in log space), and, as a second truth,
//                 their median;
//   repetitions:  --reps fields of the world, stream (seed + 37, r); each is a user's wall: the
//                 interval model is refitted to it and `design_cell` (paper cells, R* --r-min ...
//                 --r-max step 0.25, --bootstrap realisations, seed S + 1 + r) gives each answer's
//                 interval, for ±5 %/95 % and ±10 %/90 % (the main job's two questions; they share
//                 one set of realisations, src/realisation_store.h).
// --world dem instead takes the world to be the DEM: repetition r is the main job's slab at seed
// S + 1 + r, and the truth for it the geometric mean of the other slabs' answers (run_dem_world).
// --world NAME takes a source of H3's table (study_support/source_comparison.h) on the walls.
// Coverage is the fraction of repetitions whose interval holds the truth; its standard error is
// sqrt(0.95 · 0.05 / reps) (2.2 % at 100). Verdict per answer: coverage within 2 standard errors
// of 95 % (a false "no" for a correct interval in 5 % of such checks).
//
//   h9_design_coverage [--from DIR] [--reps 100] [--truth-reps 400] [--bootstrap 200] [--out DIR]
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "models/null_ensembles.h"
#include "src/cell_design.h"
#include "src/errors.h"
#include "src/realisation_store.h"
#include "src/rng.h"
#include "src/study_report.h"
#include "src/text.h"
#include "study_support/source_comparison.h"
#include "study_support/stopwatch.h"
#include "study_support/study_packings.h"
#include "study_support/study_program.h"

using namespace granforce;

namespace {

struct Question {
  double tolerance, confidence;
  std::string label;
};
const Question kQuestions[] = {{0.05, 0.95, "5pct-95"}, {0.10, 0.90, "10pct-90"}};

// The answers whose intervals are checked: direct R* and <n>, power-law R* and <n>.
struct Answers {
  double v[4], lo[4], hi[4];
};
const char* const kAnswerNames[] = {"direct_r_star", "direct_n", "power_law_r_star", "power_law_n"};

Answers answers_of(const CellDesign& d) {
  return {{d.direct.r_star, d.direct.n, d.power_law.r_star, d.power_law.n},
          {d.direct.r_star_low, d.direct.n_low, d.power_law.r_star_low, d.power_law.n_low},
          {d.direct.r_star_high, d.direct.n_high, d.power_law.r_star_high, d.power_law.n_high}};
}

std::vector<WallForceField> with_forces(const std::vector<WallForceField>& walls,
                                        const std::vector<Eigen::VectorXd>& forces) {
  std::vector<WallForceField> out = walls;
  for (size_t w = 0; w < out.size(); ++w) out[w].forces = forces[w];
  return out;
}

// One user's design-cell run on `walls` for both questions: the interval model fitted to them once,
// its realisations shared by the two (src/realisation_store.h). A numerical failure of the fit or
// the draws is what a user would get: it is kept in `failure`, and the answers are then the point
// answers with no interval (NaN ends).
template <class Options>
std::array<Answers, 2> design_both(const std::vector<WallForceField>& walls, std::uint64_t seed,
                                   const Options& design_options, std::string& failure) {
  std::shared_ptr<const ForceEnsemble> model;
  failure.clear();
  try {
    model = interval_model_factory()(walls);
  } catch (const NumericalError& e) {
    failure = e.what();
  }
  RealisationStore store(std::size_t(1) << 30);
  std::array<Answers, 2> out{};
  for (int qi = 0; qi < 2; ++qi) {
    DesignOptions opt = design_options(kQuestions[qi], seed);
    opt.interval_model = [model](const std::vector<WallForceField>&) { return model; };
    opt.realisations = &store;
    if (failure.empty()) try {
        out[qi] = answers_of(design_cell(walls, opt));
        continue;
      } catch (const NumericalError& e) {
        failure = e.what();
      }
    opt.bootstrap = 0;
    out[qi] = answers_of(design_cell(walls, opt));
    for (int j = 0; j < 4; ++j) out[qi].lo[j] = out[qi].hi[j] = kNoValue;
  }
  if (!failure.empty())  // both questions without an interval, not the first with one
    for (auto& a : out)
      for (int j = 0; j < 4; ++j) a.lo[j] = a.hi[j] = kNoValue;
  return out;
}

// An interval was given (an end at 0 or +inf, realisations beyond the grid, is still an interval).
bool has_interval(const Answers& a, int j) { return !std::isnan(a.lo[j]) && !std::isnan(a.hi[j]); }

// --world dem: the world is the DEM itself. Repetition r is the main job's slab at seed S + 1 + r
// (new positions and forces), with its own interval model and intervals; the truth for it is the
// geometric mean of the other repetitions' answers (leave one out, so no interval is scored against
// its own point). Beside coverage: the spread the intervals imply, (ln hi - ln lo) / (2 · 1.96),
// against the spread of ln answer across the slabs.
template <class Slab, class Options>
void run_dem_world(studies::StudyOutput& out, std::uint64_t seed, int reps, int bootstrap, const Slab& slab,
                   const Options& design_options) {
  StudyReport report("h9_design_coverage", "H9: coverage of the sensor-design intervals, DEM world",
                     "design-cell's 95 % intervals for R* and <n> hold the answer of the slab population (the "
                     "geometric mean over independent DEM slabs) in 95 % of slabs.");
  auto& par = report.parameters();
  par["seed"] = seed;
  par["world"] = "dem";
  par["reps"] = reps;
  par["bootstrap"] = bootstrap;
  par["slab_seeds"] = std::to_string(seed + 1) + " ... " + std::to_string(seed + static_cast<std::uint64_t>(reps));
  par["cells"] = "paper";
  const studies::Stopwatch clock;
  std::vector<Answers> got[2];
  std::vector<std::string> failures;
  for (int r = 0; r < reps; ++r) {
    const std::uint64_t s = seed + 1 + static_cast<std::uint64_t>(r);
    const auto p = slab(s);
    std::string failure;
    const auto both = design_both(p.walls, s, design_options, failure);
    if (!failure.empty()) failures.push_back("seed " + std::to_string(s) + ": " + failure);
    for (int qi = 0; qi < 2; ++qi) got[qi].push_back(both[static_cast<size_t>(qi)]);
    std::fprintf(stderr, "h9: slab %d/%d (seed %llu, %.0f s): direct R* %.4g [%.4g, %.4g] (5pct-95)\n", r + 1, reps,
                 static_cast<unsigned long long>(s), clock.seconds(), got[0].back().v[0], got[0].back().lo[0],
                 got[0].back().hi[0]);
  }
  studies::CsvTable csv({"question", "slab_seed", "answer", "value", "ci_low", "ci_high", "truth_loo", "covers"});
  std::ostringstream md;
  const double se = std::sqrt(0.95 * 0.05 / reps);
  md << "Coverage over " << reps << " independent slabs (standard error " << percent(se, 1)
     << "); truth: the geometric mean of the other slabs' answers. Spread: sd of ln answer across the slabs, "
        "against the mean sd the intervals imply ((ln hi - ln lo) / 3.92):\n\n"
        "| question | answer | geometric mean over slabs | coverage | sd across slabs | sd the intervals imply | "
        "intervals given |\n| --- | --- | ---: | ---: | ---: | ---: | ---: |\n";
  for (int qi = 0; qi < 2; ++qi)
    for (int j = 0; j < 4; ++j) {
      std::vector<double> l;
      for (const auto& a : got[qi]) l.push_back(std::log(a.v[j]));
      double sum = 0;
      for (double x : l) sum += x;
      const double n = static_cast<double>(l.size());
      double m2 = 0;
      for (double x : l) m2 += (x - sum / n) * (x - sum / n);
      const double sd = std::sqrt(m2 / (n - 1));
      long covered = 0, given = 0, widths = 0;
      double implied = 0;
      for (int r = 0; r < reps; ++r) {
        const Answers& a = got[qi][static_cast<size_t>(r)];
        const double truth = std::exp((sum - l[static_cast<size_t>(r)]) / (n - 1));
        // An interval with an end at 0 or +inf covers what lies inside it; it has no width in ln,
        // so it stays out of the implied spread.
        const bool has = has_interval(a, j);
        const bool c = has && a.lo[j] <= truth && truth <= a.hi[j];
        covered += c;
        given += has;
        if (has && a.lo[j] > 0 && std::isfinite(a.hi[j])) {
          implied += (std::log(a.hi[j]) - std::log(a.lo[j])) / (2 * 1.959964);
          ++widths;
        }
        csv.row(kQuestions[qi].label, seed + 1 + static_cast<std::uint64_t>(r), kAnswerNames[j], a.v[j], a.lo[j], a.hi[j],
                truth, c ? 1 : 0);
      }
      implied = widths > 0 ? implied / static_cast<double>(widths) : kNoValue;
      const double cov = static_cast<double>(covered) / reps;
      const std::string key = std::string(kQuestions[qi].label) + "_" + kAnswerNames[j];
      report.results()["coverage_" + key] = cov;
      report.results()["geometric_mean_" + key] = std::exp(sum / n);
      report.results()["sd_log_across_slabs_" + key] = sd;
      report.results()["sd_log_implied_" + key] = implied;
      md << "| " << kQuestions[qi].label << " | " << kAnswerNames[j] << " | " << display(std::exp(sum / n), 4) << " | "
         << percent(cov, 1) << " | " << display(sd, 3) << " | " << display(implied, 3) << " | " << given << " |\n";
      if (j < 2)
        report.verdict("Does the 95 % interval of " + std::string(kAnswerNames[j]) + " (" + kQuestions[qi].label +
                           ") cover the slab population's answer within 2 standard errors of 95 %?",
                       std::abs(cov - 0.95) <= 2 * se,
                       percent(cov, 1) + " of " + std::to_string(reps) + " slabs; spread across slabs " +
                           display(sd, 3) + " in ln, the intervals imply " + display(implied, 3));
      // The width: the implied sd against the sd across slabs, whose standard error is about
      // sd / sqrt(2 (n - 1)) for n slabs (normal ln answers).
      const double sd_se = sd / std::sqrt(2 * (n - 1));
      if (j == 0)
        report.verdict("Is the width of the " + std::string(kAnswerNames[j]) + " intervals (" + kQuestions[qi].label +
                           ") that of the spread across slabs (implied sd within 2 standard errors of it)?",
                       std::abs(implied - sd) <= 2 * sd_se,
                       "implied " + display(implied, 3) + " against " + display(sd, 3) + " ± " + display(sd_se, 2) +
                           " (ratio " + display(implied / sd, 3) + ")");
    }
  report.table(md.str());
  report.results()["failed_repetitions"] = static_cast<long>(failures.size());
  std::string p = std::to_string(failures.size()) + " of " + std::to_string(reps) +
                  " slabs got no interval (a numerical failure of the interval model; they count as not covering).";
  for (size_t i = 0; i < failures.size() && i < 5; ++i) p += "\n- " + failures[i];
  report.paragraph(p);
  report.paragraph("Each slab is one independent unit (two walls of about 4300 contacts). Time: " +
                   display(clock.seconds(), 4) + " s.");
  out.table("intervals.csv", csv);
  out.commit(report);
}

}  // namespace

int main(int argc, char** argv) {
  studies::StudyProgram study("h9_design_coverage",
                              "H9: coverage of the sensor-design intervals on the main job's slab walls");
  std::string from, cache, world_name = "interval-model";
  int reps = 100, truth_reps = 400, bootstrap = 200;
  double r_min = 1, r_max = 35;
  CLI::App& app = study.app;
  app.add_option("--from", from, "packing directory whose walls give the positions (default: the main job's slab)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--cache", cache, "where the default slab is cached (default: packings/ beside --out)");
  study.seed_option("slab, world and interval seed");
  study.threads_option(0, 0, "OpenMP threads of the analyser and the DEM (0: default)");
  app.add_option("--reps", reps, "repetitions (walls drawn from the world, each with its own intervals)")
      ->check(CLI::Range(3, 100000))
      ->capture_default_str();
  app.add_option("--truth-reps", truth_reps, "world fields behind each truth")
      ->check(CLI::Range(50, 100000))
      ->capture_default_str();
  app.add_option("--bootstrap", bootstrap, "interval-model realisations per interval (>= 100)")
      ->check(CLI::Range(100, 100000))
      ->capture_default_str();
  app.add_option("--world", world_name,
                 "the world the walls are drawn from: interval-model (fitted to the walls), dem (a new slab per "
                 "repetition, seeds S+1 ...), or a source of H3's "
                 "table by its label or generator name (e.g. exchange: conservative, with the DEM's variance "
                 "suppression)")
      ->capture_default_str();
  app.add_option("--r-min", r_min, "smallest R*")->capture_default_str();
  app.add_option("--r-max", r_max, "largest R* (the main job's slab: 35)")->capture_default_str();
  return study.run(argc, argv, [&](studies::StudyOutput& out) {
    const std::uint64_t seed = study.seed;
    if (study.threads > 0) omp_set_num_threads(study.threads);
    // The main job's slab at seed s (made once, then reused from the cache).
    auto slab = [&](std::uint64_t s) {
      if (cache.empty()) cache = studies::default_cache(study.out);
      out.keep_outside("--cache", cache);
      return studies::main_job_slab(cache, s, study.threads);
    };
    auto design_options = [&](const Question& q, std::uint64_t s) {
      DesignOptions opt;
      opt.tolerance = q.tolerance;
      opt.confidence = q.confidence;
      opt.cells.r_min = r_min;
      opt.cells.r_max = r_max;
      opt.cells.r_step = 0.25;
      opt.cells.cells = CellEstimator::paper;
      opt.bootstrap = bootstrap;
      opt.seed = s;
      return opt;
    };
    if (world_name == "dem") {
      if (!from.empty()) throw InputError("--from: not with --world dem (each repetition is a slab of its own)");
      run_dem_world(out, seed, reps, bootstrap, slab, design_options);
      return;
    }
    std::vector<WallForceField> walls;
    std::string source = from;
    if (!from.empty()) {
      out.keep_outside("--from", from);
      walls = studies::load_packing_dir(from).walls;
    } else {
      const auto p = slab(seed);
      walls = p.walls;
      source = p.dir;
    }
    if (walls.empty()) throw InputError("--from " + from + ": no walls");
    long contacts = 0;
    for (const auto& w : walls) contacts += w.size();

    StudyReport report("h9_design_coverage", "H9: coverage of the sensor-design intervals",
                       "design-cell's 95 % intervals for R* and <n> (direct and power-law answers) hold the truth "
                       "in 95 % of walls drawn from the interval model on the same positions.");
    auto& par = report.parameters();
    par["seed"] = seed;
    par["source"] = source;
    par["walls"] = walls.size();
    par["contacts"] = contacts;
    par["reps"] = reps;
    par["truth_reps"] = truth_reps;
    par["bootstrap"] = bootstrap;
    par["r_min"] = r_min;
    par["r_max"] = r_max;
    par["cells"] = "paper";
    par["threads"] = study.threads;

    const auto factory = interval_model_factory();
    std::shared_ptr<const ForceEnsemble> world;
    if (world_name == "interval-model") {
      world = factory(walls);
    } else {
      const auto sources = standard_sources();
      const auto it = std::find_if(sources.begin(), sources.end(), [&](const SourceSpec& x) {
        return x.generator != "measured" && (x.label == world_name || x.generator == world_name);
      });
      if (it == sources.end()) throw InputError("--world " + world_name + ": not interval-model nor a source of H3");
      for (const auto& [k, v] : it->options)
        if (v.find("{layout}") != std::string::npos)
          throw InputError("--world " + world_name + ": a source that reads the wall files is not a world here");
      world = source_ensemble_factory(*it, std::vector<std::string>(walls.size()))(walls);
    }
    par["world"] = world_name;
    std::fprintf(stderr, "h9: world: %s\n", world->description().c_str());
    report.paragraph("World (fitted to " + std::to_string(walls.size()) + " walls, " + std::to_string(contacts) +
                     " contacts of " + source + "): " + world->description() + ".");
    const studies::Stopwatch clock;

    // Truth: the point answers on world fields (no interval).
    std::vector<std::vector<std::vector<double>>> truth_values(2, std::vector<std::vector<double>>(4));
    studies::CsvTable tcsv({"question", "k", "direct_r_star", "direct_n", "power_law_r_star", "power_law_n"});
    for (int k = 0; k < truth_reps; ++k) {
      Rng rng = make_stream(seed + 31, static_cast<std::uint64_t>(k));
      const auto fields = with_forces(walls, world->draw(rng));
      for (int qi = 0; qi < 2; ++qi) {
        DesignOptions opt = design_options(kQuestions[qi], seed + 1 + static_cast<std::uint64_t>(k));
        opt.bootstrap = 0;
        const Answers a = answers_of(design_cell(fields, opt));
        for (int j = 0; j < 4; ++j) truth_values[qi][j].push_back(a.v[j]);
        tcsv.row(kQuestions[qi].label, k, a.v[0], a.v[1], a.v[2], a.v[3]);
      }
      if ((k + 1) % 50 == 0)
        std::fprintf(stderr, "h9: truth %d/%d (%.0f s)\n", k + 1, truth_reps, clock.seconds());
    }
    out.table("truth.csv", tcsv);
    // Geometric mean and median of each answer; an answer that never reaches the confidence
    // (infinite) is counted, and the truth needs all of them finite.
    double truth_gm[2][4], truth_med[2][4];
    for (int qi = 0; qi < 2; ++qi)
      for (int j = 0; j < 4; ++j) {
        std::vector<double> v = truth_values[qi][j];
        const auto bad = std::count_if(v.begin(), v.end(), [](double x) { return !(x > 0) || !std::isfinite(x); });
        if (bad > 0)
          throw NumericalError(std::string("h9: ") + kAnswerNames[j] + " (" + kQuestions[qi].label + ") is not finite in " +
                               std::to_string(bad) + " of " + std::to_string(v.size()) +
                               " world fields: raise --r-max");
        double l = 0;
        for (double x : v) l += std::log(x);
        truth_gm[qi][j] = std::exp(l / static_cast<double>(v.size()));
        std::sort(v.begin(), v.end());
        const size_t h = v.size() / 2;
        truth_med[qi][j] = v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
      }

    // Does the world reproduce the source walls' own answers? Their rank among the truth draws.
    for (int qi = 0; qi < 2; ++qi) {
      DesignOptions opt = design_options(kQuestions[qi], seed);
      opt.bootstrap = 0;
      const Answers own = answers_of(design_cell(walls, opt));
      for (int j = 0; j < 2; ++j) {
        const auto& v = truth_values[qi][j];
        double below = 0, above = 0;
        for (double x : v) {
          if (x < own.v[j]) below += 1;
          else if (x > own.v[j]) above += 1;
          else below += 0.5, above += 0.5;
        }
        const double p = std::min(1.0, 2 * std::min(below, above) / static_cast<double>(v.size()));
        const std::string key = std::string(kQuestions[qi].label) + "_" + kAnswerNames[j];
        report.results()["source_" + key] = own.v[j];
        report.results()["source_rank_p_" + key] = p;
        report.verdict("Does the world reproduce the source walls' own " + std::string(kAnswerNames[j]) + " (" +
                           kQuestions[qi].label + "; two-sided rank p >= 0.05 among the truth draws)?",
                       p >= 0.05,
                       "source " + display(own.v[j], 4) + ", world " + display(truth_gm[qi][j], 4) +
                           " (geometric mean of " + std::to_string(v.size()) + "), rank p = " + display(p, 2));
      }
    }

    // Repetitions: a wall drawn from the world, its own interval model, the two questions.
    studies::CsvTable csv({"question", "rep", "answer", "value", "ci_low", "ci_high", "truth_gm", "truth_median",
                           "covers_gm", "covers_median"});
    long covered_gm[2][4] = {}, covered_med[2][4] = {}, finite[2][4] = {}, failed[1] = {};
    std::vector<std::string> failures;
    for (int r = 0; r < reps; ++r) {
      Rng rng = make_stream(seed + 37, static_cast<std::uint64_t>(r));
      const auto fields = with_forces(walls, world->draw(rng));
      std::string failure;
      const auto both = design_both(fields, seed + 1 + static_cast<std::uint64_t>(r), design_options, failure);
      if (!failure.empty()) {
        ++failed[0];
        failures.push_back("repetition " + std::to_string(r) + ": " + failure);
      }
      for (int qi = 0; qi < 2; ++qi)
        for (int j = 0; j < 4; ++j) {
          const Answers& a = both[static_cast<size_t>(qi)];
          const bool ok = has_interval(a, j);
          const bool cg = ok && a.lo[j] <= truth_gm[qi][j] && truth_gm[qi][j] <= a.hi[j];
          const bool cm = ok && a.lo[j] <= truth_med[qi][j] && truth_med[qi][j] <= a.hi[j];
          finite[qi][j] += ok;
          covered_gm[qi][j] += cg;
          covered_med[qi][j] += cm;
          csv.row(kQuestions[qi].label, r, kAnswerNames[j], a.v[j], a.lo[j], a.hi[j], truth_gm[qi][j],
                  truth_med[qi][j], cg ? 1 : 0, cm ? 1 : 0);
        }
      std::fprintf(stderr, "h9: repetition %d/%d (%.0f s): direct R* covered %ld/%d (5pct-95), %ld failed\n", r + 1,
                   reps, clock.seconds(), covered_gm[0][0], r + 1, failed[0]);
    }
    out.table("intervals.csv", csv);

    const double se = std::sqrt(0.95 * 0.05 / reps);
    std::ostringstream md;
    md << "Coverage of the 95 % intervals over " << reps << " repetitions (standard error " << percent(se, 1)
       << "), against the geometric-mean truth (and the median truth), " << truth_reps << " world fields behind "
       << "each truth:\n\n| question | answer | truth (geometric mean / median) | coverage | coverage (median truth) | "
          "intervals given |\n| --- | --- | ---: | ---: | ---: | ---: |\n";
    for (int qi = 0; qi < 2; ++qi)
      for (int j = 0; j < 4; ++j) {
        const double cg = static_cast<double>(covered_gm[qi][j]) / reps;
        const double cm = static_cast<double>(covered_med[qi][j]) / reps;
        const std::string key = std::string(kQuestions[qi].label) + "_" + kAnswerNames[j];
        report.results()["coverage_" + key] = cg;
        report.results()["coverage_median_truth_" + key] = cm;
        report.results()["truth_" + key] = truth_gm[qi][j];
        md << "| " << kQuestions[qi].label << " | " << kAnswerNames[j] << " | " << display(truth_gm[qi][j], 4) << " / "
           << display(truth_med[qi][j], 4) << " | " << percent(cg, 1) << " | " << percent(cm, 1) << " | "
           << finite[qi][j] << " |\n";
        if (j < 2)  // the direct answer is the one design-cell prefers and the main job quotes
          report.verdict("Does the 95 % interval of " + std::string(kAnswerNames[j]) + " (" + kQuestions[qi].label +
                             ") cover within 2 standard errors of 95 %?",
                         std::abs(cg - 0.95) <= 2 * se,
                         percent(cg, 1) + " of " + std::to_string(reps) + " (median truth: " + percent(cm, 1) + ")");
      }
    report.table(md.str());
    report.results()["failed_repetitions"] = failed[0];
    {
      std::string p = std::to_string(failed[0]) + " of " + std::to_string(reps) +
                      " repetitions got no interval: design-cell stopped with a numerical failure (they count as "
                      "not covering).";
      for (size_t i = 0; i < failures.size() && i < 5; ++i) p += "\n- " + failures[i];
      report.paragraph(p);
    }
    report.paragraph("Each repetition is one independent wall set (" + std::to_string(walls.size()) +
                     " walls); the truth rests on " + std::to_string(truth_reps) + " more. Time: " +
                     display(clock.seconds(), 4) + " s.");
    // Figure: the 5pct-95 direct R* intervals, sorted by their point value, against the truth.
    out.text("direct_r_star.csv", [&] {
      std::vector<std::array<double, 3>> v;
      std::istringstream in(csv.str());
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line))
        if (line.rfind("5pct-95,", 0) == 0 && line.find(",direct_r_star,") != std::string::npos) {
          std::istringstream f(line);
          std::string c[6];
          for (auto& x : c) std::getline(f, x, ',');
          v.push_back({std::stod(c[3]), std::stod(c[4]), std::stod(c[5])});
        }
      std::sort(v.begin(), v.end());
      std::ostringstream o;
      o << "order,value,ci_low,ci_high\n";
      for (size_t i = 0; i < v.size(); ++i) o << i << ',' << v[i][0] << ',' << v[i][1] << ',' << v[i][2] << '\n';
      return o.str();
    }());
    out.figure("direct_r_star",
               "set datafile separator ','\nset xlabel 'repetition (sorted by its R*)'\n"
               "set ylabel 'R* for ±5 % at 95 %'\nset key top left\n"
               "plot 'direct_r_star.csv' skip 1 using 1:2:3:4 with yerrorbars pt 7 ps 0.5 title '95 % interval', " +
                   display(truth_gm[0][0], 6) + " with lines lw 2 title 'truth (geometric mean)'",
               900, 500);
    report.figure("direct_r_star.png", "direct R* (±5 %/95 %) of each repetition with its interval, and the truth");
    out.commit(report);
  });
}
