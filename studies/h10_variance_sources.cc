// H10 variance sources: what makes a wall's pressure-cell variance small. Hypothesis: the DEM
// walls' σ_P(R) lies below that of every same-position model whose forces are drawn independently
// of the positions (the shuffle; the Gaussian copula behind the intervals), because the forces
// are coupled to the contact geometry (where more contacts share a load, each carries less) as
// well as anti-correlated; such models have no coupling and cannot go below the geometric floor
// var(μ n), which the walls reach.
//
// Provenance: the walls of one packing directory (--from; default the main job's periodic slab,
// `granforce dem --box 100,100,12 --periodic xy --volume-fraction 0.68 --seed S`, reused from
// --cache) or any wall CSVs (--walls, e.g. another code's). Per wall, paper cells at R* = r_min ...
// r_max, and the split of src/cell_variance_sources.h: var(S) = geometry + own + correlation +
// coupling - offset. The same split for --null-reps realisations of two nulls on the same
// positions, each realisation one field per wall: shuffle (stream (seed + 17, k)) and the interval
// model, the Gaussian copula fitted to the walls (stream (seed + 18, k)).
//
//   h10_variance_sources [--from DIR | --walls A.csv,B.csv] [--r-max 20] [--r-test 13]
//                        [--null-reps 99] [--seed 1] [--out out/h10_variance_sources]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "models/null_ensembles.h"
#include "src/cell_statistics.h"
#include "src/cell_variance_sources.h"
#include "src/errors.h"
#include "src/field_csv.h"
#include "src/rng.h"
#include "src/sample_statistics.h"
#include "src/study_report.h"
#include "src/text.h"
#include "study_support/study_packings.h"
#include "study_support/study_program.h"

using namespace granforce;

namespace {

using Split = std::vector<VarianceSources>;  // per radius

// Every wall's split of one field (forces[w] on wall w), and their pool.
struct FieldSplit {
  std::vector<Split> walls;
  Split pooled;
};

FieldSplit split_field(const std::vector<CellVarianceSources>& cells, const std::vector<Eigen::VectorXd>& forces) {
  FieldSplit s;
  for (size_t w = 0; w < cells.size(); ++w) s.walls.push_back(cells[w].decompose(forces[w]));
  s.pooled = pool_variance_sources(s.walls);
  return s;
}

// A null's realisations, each split like the walls.
std::vector<FieldSplit> null_splits(const ForceEnsemble& model, const std::vector<CellVarianceSources>& cells,
                                    std::uint64_t seed, int reps, const char* tag) {
  std::vector<FieldSplit> out;
  for (int k = 0; k < reps; ++k) {
    Rng rng = make_stream(seed, static_cast<std::uint64_t>(k));
    out.push_back(split_field(cells, model.draw(rng)));
    if ((k + 1) % 20 == 0 || k + 1 == reps) std::fprintf(stderr, "h10: %s %d/%d\n", tag, k + 1, reps);
  }
  return out;
}

// One number of each realisation's pooled split at radius k.
template <class F>
std::vector<double> at_radius(const std::vector<FieldSplit>& reps, size_t k, F f) {
  std::vector<double> v;
  for (const auto& r : reps) v.push_back(f(r.pooled[k]));
  return v;
}

// The realisations' pooled σ_P² at radius k over `scale` (the walls' own iid variance).
std::vector<double> totals_over(const std::vector<FieldSplit>& reps, size_t k, double scale) {
  return at_radius(reps, k, [scale](const VarianceSources& v) { return v.total / scale; });
}

double total_over_floor(const VarianceSources& v) { return v.total / v.geometry; }
double coupling_over_iid(const VarianceSources& v) { return v.coupling / v.iid(); }

}  // namespace

int main(int argc, char** argv) {
  studies::StudyProgram study("h10_variance_sources",
                              "H10: where the wall pressure's cell variance comes from (geometry, correlation, coupling)");
  std::string from, walls_list, cache;
  CellOptions cells;
  cells.r_min = 1;
  cells.r_max = 20;
  cells.r_step = 1;
  double r_test = 13;
  int null_reps = 99;
  CLI::App& app = study.app;
  app.add_option("--from", from, "packing directory whose walls to split (default: the main job's slab)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--walls", walls_list, "wall CSVs instead of --from, comma-separated (any code's walls)");
  app.add_option("--cache", cache, "where the default slab is cached (default: packings/ beside --out)");
  study.seed_option("slab and null seed");
  study.threads_option(0, 0, "OpenMP threads of the DEM and the analyser (0: default)");
  app.add_option("--r-min", cells.r_min, "smallest R*")->capture_default_str();
  app.add_option("--r-max", cells.r_max, "largest R* (walls with edges: at most the largest R*_max they allow)")
      ->capture_default_str();
  app.add_option("--r-step", cells.r_step, "R* step")->capture_default_str();
  app.add_option("--r-test", r_test, "R* of the verdicts (the grid radius nearest to it)")->capture_default_str();
  app.add_option("--null-reps", null_reps, "realisations of each null (one field per wall each)")
      ->check(CLI::Range(19, 100000))
      ->capture_default_str();
  return study.run(argc, argv, [&](studies::StudyOutput& out) {
    const std::uint64_t seed = study.seed;
    if (!from.empty() && !walls_list.empty()) throw InputError("--from and --walls: give one of them");
    std::vector<WallForceField> walls;
    std::string source;
    if (!walls_list.empty()) {
      std::vector<std::string> files;
      std::stringstream ss(walls_list);
      for (std::string f; std::getline(ss, f, ',');) {
        if (f.empty()) throw InputError("--walls '" + walls_list + "': an empty file name");
        out.keep_outside("--walls", f);
        files.push_back(f);
      }
      walls = read_field_csvs(files);
      source = walls_list;
    } else if (!from.empty()) {
      out.keep_outside("--from", from);
      walls = studies::load_packing_dir(from).walls;
      source = from;
    } else {
      if (cache.empty()) cache = studies::default_cache(study.out);
      out.keep_outside("--cache", cache);
      const auto p = studies::main_job_slab(cache, seed, study.threads);
      walls = p.walls;
      source = p.dir;
    }
    if (walls.empty()) throw InputError("no walls in " + source);
    std::vector<CellVarianceSources> layouts;
    for (const auto& w : walls) layouts.emplace_back(w, cells);  // InputError naming the largest R*_max
    std::vector<Eigen::VectorXd> own;
    for (const auto& w : walls) own.push_back(w.forces);
    const FieldSplit data = split_field(layouts, own);
    const Split& d = data.pooled;
    size_t kt = 0;
    for (size_t k = 0; k < d.size(); ++k)
      if (std::abs(d[k].r_star - r_test) < std::abs(d[kt].r_star - r_test)) kt = k;
    const double rt = d[kt].r_star;

    std::fprintf(stderr, "h10: %zu walls; nulls on the same positions (%d realisations each)\n", walls.size(), null_reps);
    const auto shuffle_model = null_ensemble_factory("shuffle")(walls);
    const auto copula_model = interval_model_factory()(walls);
    const auto shuffle = null_splits(*shuffle_model, layouts, seed + 17, null_reps, "shuffle");
    const auto copula = null_splits(*copula_model, layouts, seed + 18, null_reps, "interval model");

    StudyReport report("h10_variance_sources", "H10: where the cell variance of wall pressure comes from",
                       "The walls' cell pressures vary less than those of every same-position model whose forces "
                       "are drawn independently of the positions, because the forces are coupled to the contact "
                       "geometry as well as anti-correlated; such models cannot go below the geometric floor "
                       "var(μ n), which the walls reach.");
    auto& par = report.parameters();
    par["seed"] = seed;
    par["source"] = source;
    par["walls"] = static_cast<int>(walls.size());
    par["r_min"] = cells.r_min;
    par["r_max"] = cells.r_max;
    par["r_step"] = cells.r_step;
    par["r_test"] = rt;
    par["null_reps"] = null_reps;
    par["shuffle"] = shuffle_model->description();
    par["interval_model"] = copula_model->description();

    studies::CsvTable csv({"r_star", "mean_count", "cells", "total", "geometry", "own", "correlation", "coupling",
                           "offset", "total_over_iid", "floor_over_iid", "shuffle_total_over_iid",
                           "copula_total_over_iid", "copula_low", "copula_high", "walls_below_floor"});
    std::ostringstream md;
    md << "Pooled over " << walls.size()
       << " walls (each term divided by the walls' iid variance geometry + own at that R; paper cells overlap, "
          "so the independent units are the walls). Nulls: the mean of "
       << null_reps << " realisations; the copula's central 95 % in brackets.\n\n"
       << "| R* | ⟨n⟩ | σ_P²/iid | floor var(μn)/iid | own | correlation | coupling | shuffle | copula | walls below the "
          "floor |\n| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: |\n";
    for (size_t k = 0; k < d.size(); ++k) {
      const double iid = d[k].iid();
      // Every column over the walls' own iid variance, so the nulls' σ_P² read on the walls' scale.
      const auto sh = totals_over(shuffle, k, iid), co = totals_over(copula, k, iid);
      double sh_mean = 0, co_mean = 0;
      for (double x : sh) sh_mean += x / static_cast<double>(sh.size());
      for (double x : co) co_mean += x / static_cast<double>(co.size());
      std::vector<double> cq = co;
      const double lo = quantile_inplace(cq, 0.025), hi = quantile_inplace(cq, 0.975);
      int below = 0;
      for (const auto& w : data.walls) below += w[k].total < w[k].geometry;
      csv.row(d[k].r_star, d[k].mean_count, d[k].cells, d[k].total, d[k].geometry, d[k].own, d[k].correlation,
              d[k].coupling, d[k].offset, d[k].total / iid, d[k].geometry / iid, sh_mean, co_mean, lo, hi, below);
      md << "| " << display(d[k].r_star, 3) << " | " << display(d[k].mean_count, 4) << " | "
         << fixed(d[k].total / iid, 3) << " | " << fixed(d[k].geometry / iid, 3) << " | " << fixed(d[k].own / iid, 3)
         << " | " << fixed_signed(d[k].correlation / iid, 3) << " | " << fixed_signed(d[k].coupling / iid, 3) << " | "
         << fixed(sh_mean, 3) << " | " << fixed(co_mean, 3) << " [" << fixed(lo, 3) << ", " << fixed(hi, 3) << "] | "
         << below << " of " << walls.size() << " |\n";
    }
    out.table("variance_sources.csv", csv);
    report.table(md.str());

    // Verdicts at R*_test.
    const VarianceSources& v = d[kt];
    const std::string at = "R* = " + display(rt, 3) + " (⟨n⟩ = " + display(v.mean_count, 4) + ")";
    // Each wall is one unit: σ_P²/floor per wall, their mean and its standard error.
    std::vector<double> ratio;
    std::string per_wall;
    for (size_t w = 0; w < data.walls.size(); ++w) {
      const auto& x = data.walls[w][kt];
      // Every cell with the same count (a lattice) has no floor to compare with.
      if (!(x.geometry > 0))
        throw NumericalError("wall " + std::to_string(w + 1) + ": every cell at " + display(rt, 3) +
                             " holds the same number of contacts (var(μ n) = 0): there is no geometric floor; "
                             "choose another --r-test");
      ratio.push_back(x.total / x.geometry);
      per_wall += (w ? ", " : "") + fixed(ratio.back(), 3);
    }
    double r_mean = 0, r_var = 0;
    for (double x : ratio) r_mean += x / static_cast<double>(ratio.size());
    for (double x : ratio) r_var += (x - r_mean) * (x - r_mean) / std::max<double>(1.0, static_cast<double>(ratio.size()) - 1);
    const double r_se = std::sqrt(r_var / static_cast<double>(ratio.size()));
    const auto sh_floor = at_radius(shuffle, kt, total_over_floor), co_floor = at_radius(copula, kt, total_over_floor);
    const double sh_min = *std::min_element(sh_floor.begin(), sh_floor.end());
    const double co_min = *std::min_element(co_floor.begin(), co_floor.end());
    report.results()["total_over_floor"] = v.total / v.geometry;
    report.results()["total_over_floor_per_wall_mean"] = {r_mean, r_se};
    report.results()["total_over_iid"] = v.total / v.iid();
    report.results()["coupling_over_iid"] = v.coupling / v.iid();
    report.results()["correlation_over_iid"] = v.correlation / v.iid();
    const NullStatistic vs_shuffle = rank_test(v.total / v.iid(), totals_over(shuffle, kt, v.iid()));
    const NullStatistic vs_copula = rank_test(v.total / v.iid(), totals_over(copula, kt, v.iid()));
    report.results()["shuffle_rank_p"] = vs_shuffle.p_value;
    report.verdict("Do the walls' cell pressures vary less than the shuffle's on the same positions at " + at +
                       " (rank p <= 0.05)?",
                   vs_shuffle.p_value <= 0.05 && v.total / v.iid() < vs_shuffle.mean,
                   "σ_P²/iid: walls " + fixed(v.total / v.iid(), 3) + ", shuffle " + fixed(vs_shuffle.mean, 3) + " ± " +
                       fixed(vs_shuffle.sd, 3) + " (rank p " + fixed(vs_shuffle.p_value, 3) + ")");
    report.verdict("Do the walls reach the geometric floor var(μ n) at " + at +
                       " (σ_P²/floor, mean over walls, at most 1 + 2 standard errors), which no null realisation "
                       "reaches?",
                   r_mean <= 1 + 2 * r_se && sh_min > 1 && co_min > 1,
                   "per wall " + per_wall + " (mean " + fixed(r_mean, 3) + " ± " + fixed(r_se, 3) + ", " +
                       std::to_string(ratio.size()) + " walls); the lowest of " + std::to_string(null_reps) +
                       " realisations: shuffle " + fixed(sh_min, 3) + ", copula " + fixed(co_min, 3));
    const NullStatistic coupling = rank_test(v.coupling / v.iid(), at_radius(shuffle, kt, coupling_over_iid));
    report.results()["coupling_rank_p_shuffle"] = coupling.p_value;
    report.verdict("Are the forces coupled to the contact geometry at " + at +
                       " (the coupling term outside the shuffle null, rank p <= 0.05)?",
                   coupling.p_value <= 0.05,
                   "coupling/iid " + fixed_signed(v.coupling / v.iid(), 3) + " against the shuffle's " +
                       fixed_signed(coupling.mean, 3) + " ± " + fixed(coupling.sd, 3) + " (rank p " +
                       fixed(coupling.p_value, 3) + ")");
    const NullStatistic& repro = vs_copula;
    report.results()["copula_rank_p"] = repro.p_value;
    report.verdict("Does the interval model (the Gaussian copula fitted to the walls) reproduce their σ_P² at " + at +
                       " (rank p >= 0.05 among its realisations)?",
                   repro.p_value >= 0.05,
                   "walls σ_P²/iid " + fixed(v.total / v.iid(), 3) + ", copula " + fixed(repro.mean, 3) + " ± " +
                       fixed(repro.sd, 3) + " (rank p " + fixed(repro.p_value, 3) + ")");
    report.paragraph(
        "Reading: σ_P²/iid below 1 is sub-CLT. Forces drawn independently of the positions can lower it only through "
        "the correlation term (own + correlation = var(G) >= 0), never below the floor var(μn)/iid; the walls' "
        "coupling term is what takes them below it. Units: " +
        std::to_string(walls.size()) + " walls (" + std::to_string(static_cast<long>(v.cells)) +
        " overlapping cells at " + at + "); nulls: " + std::to_string(null_reps) +
        " realisations each, one field per wall.");

    out.figure("variance_ratio",
               "set datafile separator ','\nset key right center\nset xlabel 'R*'\nset ylabel 'σ_P² / (geometry + own)'\n"
               "set title 'cell variance against the iid variance on the same positions'\n"
               "plot 'variance_sources.csv' skip 1 using 1:10 with linespoints pt 7 title 'walls', \\\n"
               "     '' skip 1 using 1:11 with lines dt 2 lw 2 title 'geometric floor var(μn)', \\\n"
               "     '' skip 1 using 1:12 with linespoints pt 4 title 'shuffle (mean)', \\\n"
               "     '' skip 1 using 1:13:14:15 with yerrorlines pt 6 title 'interval model: copula (mean, 95 %)'\n",
               900, 600);
    out.figure("variance_terms",
               "set datafile separator ','\nset key outside right\nset xlabel 'R*'\nset ylabel 'term / (geometry + own)'\n"
               "set title 'the walls: var(S) = geometry + own + correlation + coupling - offset'\n"
               "iid(c)=column(5)+column(6)\n"
               "plot 'variance_sources.csv' skip 1 using 1:($5/iid(0)) with linespoints title 'geometry', \\\n"
               "     '' skip 1 using 1:($6/iid(0)) with linespoints title 'own', \\\n"
               "     '' skip 1 using 1:($7/iid(0)) with linespoints title 'correlation', \\\n"
               "     '' skip 1 using 1:($8/iid(0)) with linespoints title 'coupling', \\\n"
               "     '' skip 1 using 1:10 with linespoints pt 7 lw 2 title 'total', 0 with lines lc 'black' notitle\n",
               1000, 600);
    report.figure("variance_ratio.png", "σ_P² of the walls, the geometric floor and the nulls, over the iid variance");
    report.figure("variance_terms.png", "the walls' variance, term by term");
    out.commit(report);
  });
}
