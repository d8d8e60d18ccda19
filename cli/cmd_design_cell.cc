// granforce design-cell: the pressure-cell size for a reading within ±tolerance of the mean with a
// given confidence, from measured walls (files or --from DIR) or a force model on RSA layouts.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "dem/packing_dir.h"
#include "models/generator_table.h"
#include "models/null_ensembles.h"
#include "models/realisation_sampler.h"
#include "models/rsa_layout.h"
#include "src/analysis_json.h"
#include "src/atomic_file.h"
#include "src/cell_design.h"
#include "cli/commands.h"
#include "cli/guards.h"
#include "command_line/option_checks.h"
#include "src/errors.h"
#include "src/field_csv.h"
#include "src/figures.h"
#include "src/json_summary.h"
#include "src/output_set.h"
#include "src/text.h"

namespace granforce::cli {
namespace {

namespace fs = std::filesystem;

constexpr double kPeriodicDefaultRMax = 35;

struct DesignArgs {
  std::vector<std::string> files;
  std::string from, model;
  std::vector<std::string> params;
  double lx = 80, ly = 80, radius_ratio = 2;
  int realisations = 10;
  double tolerance = 0.05, confidence = 0.95;
  double r_min = 1, r_max = 10, r_step = 0.25;
  bool r_max_given = false;
  std::string cells = "paper";
  long max_cells_per_wall = 0;
  int bootstrap = 200;
  double n_min = 5, max_wall_fraction = 0.10;
  std::uint64_t seed = 1;
  std::string json, out = "design";
};

// Model fields: the realisations `granforce generate --seed S --realisations K` writes
// (models/realisation_sampler.h), so both commands see the same walls.
std::vector<WallForceField> model_fields(const DesignArgs& a) {
  GeneratorOptions options;
  for (const auto& kv : a.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw InputError("--param " + kv + ": expected KEY=VALUE");
    options.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  if (find_generator(a.model).needs_layout_forces)
    throw InputError("--model " + a.model + " needs a measured field; use --from or files");
  const auto gen = make_generator(a.model, options);
  RealisationPlan plan;
  plan.seed = a.seed;
  plan.count = a.realisations;
  plan.rsa.lx = a.lx;
  plan.rsa.ly = a.ly;
  plan.rsa.radius_ratio = a.radius_ratio;
  plan.generator_name = a.model;
  RealisationSampler sampler(*gen, plan);
  std::vector<WallForceField> out;
  for (int k = 0; k < a.realisations; ++k) out.push_back(sampler.sample(k));
  return out;
}

void run(const DesignArgs& a) {
  const int sources = !a.files.empty() + !a.from.empty() + !a.model.empty();
  if (sources != 1) throw InputError("give exactly one of: wall files, --from DIR, --model NAME");
  OutputSet set("--out", a.out);
  if (!a.json.empty()) set.check_extra("--json", a.json);
  double r_max = a.r_max;
  check_analysis_size(a.r_min, r_max, a.r_step, a.bootstrap);
  std::vector<std::string> files = a.files;
  // A packing directory is read only when complete (its manifest matches).
  if (!a.from.empty()) files = dem::packing_wall_files(a.from);
  for (const auto& f : files) set.check_input(f);
  const auto walls = a.model.empty() ? read_field_csvs(files) : model_fields(a);
  // Periodic walls without --r-max: R*_max = 35, or half the shorter period if less. A periodic
  // wall loses no centre to a large R_max, and the direct answer exists only inside the grid,
  // for the interval's realisations too: measured on the main job's 100 x 100 slab (seed 1,
  // b673fcc), ±5 %/95 % needs R* = 13.5 (the cube's power law said 12.1), and with R*_max = 25
  // enough realisations had not reached the confidence to drop the interval's lower end to 0
  // ([0, 16.2]; [10.6, 16.2] at 35). The cost stays linear in the contacts (a cell at R* = 35
  // holds ~1600): 17 s against 15 s on a 100 x 100 slab.
  const bool all_periodic = !walls.empty() && std::all_of(walls.begin(), walls.end(),
                                                          [](const WallForceField& w) { return w.wall.periodic; });
  if (!a.r_max_given && all_periodic) {
    r_max = kPeriodicDefaultRMax;
    for (const auto& w : walls) r_max = std::min(r_max, 0.5 * std::min(w.wall.lx, w.wall.ly) / w.wall.r_max);
    std::fprintf(stderr, "design-cell: periodic walls: R*_max = %g (--r-max to change)\n", r_max);
  }
  DesignOptions opt;
  opt.tolerance = a.tolerance;
  opt.confidence = a.confidence;
  opt.cells.r_min = a.r_min;
  opt.cells.r_max = r_max;
  opt.cells.r_step = a.r_step;
  opt.cells.cells = parse_cell_estimator(a.cells);
  opt.cells.max_cells_per_wall = a.max_cells_per_wall;
  opt.bootstrap = a.bootstrap;
  opt.n_min = a.n_min;
  opt.max_wall_fraction = a.max_wall_fraction;
  opt.seed = a.seed;
  opt.interval_model = interval_model_factory();
  opt.progress = true;
  const CellDesign d = design_cell(walls, opt);

  set.write("design.csv", [&](std::ostream& o) { o << to_csv(d); });
  const Json inputs = a.model.empty() ? Json(files)
                                      : Json{{"model", a.model},
                                             {"params", a.params},
                                             {"lx", a.lx},
                                             {"ly", a.ly},
                                             {"radius_ratio", a.radius_ratio},
                                             {"realisations", a.realisations}};
  Json j = design_to_json(inputs, opt, d);

  set.figure("design",
             "set datafile separator ','\nset xlabel 'R^* = R / r_{max}'\n"
             "set ylabel 'fraction of cells within ±" +
                 finite_or(100 * a.tolerance, 6, "inf") +
                 " % of μ_P'\n"
                 "set key bottom right\nset yrange [0:1]\n"
                 "plot 'design.csv' skip 1 using 1:4 with linespoints pt 7 title 'measured coverage', " +
                 finite_or(a.confidence, 6, "inf") + " with lines dt 2 title 'confidence " +
                 finite_or(a.confidence, 6, "inf") + "'",
             700, 500);
  set.commit(j);

  std::printf("pressure cell for ±%g %% of the mean pressure with probability %g (%s cells):\n", 100 * a.tolerance,
              a.confidence, a.cells.c_str());
  std::printf("  %-44s %10s %22s %10s %22s\n", "method", "n", "95% CI", "R*", "95% CI");
  for (const DesignAnswer* x : {&d.direct, &d.power_law, &d.clt})
    std::printf("  %-44s %10s %22s %10s %22s %s\n", x->method.c_str(), finite_or(x->n, 6, "inf").c_str(),
                ("[" + finite_or(x->n_low, 6, "inf") + ", " + finite_or(x->n_high, 6, "inf") + "]").c_str(),
                finite_or(x->r_star, 6, "inf").c_str(),
                ("[" + finite_or(x->r_star_low, 6, "inf") + ", " + finite_or(x->r_star_high, 6, "inf") + "]").c_str(),
                x->note.c_str());
  std::printf("  measured exponent s = %.3f [%.3f, %.3f] (CLT: -2); %ld cells; answer: %s\n", d.exponent,
              d.exponent_low, d.exponent_high, d.cells_used, d.answer.c_str());
  if (!d.interval_method.empty())
    std::printf("  intervals: %s (%d realisations)\n", d.interval_method.c_str(), d.realisations);
  for (const auto& w : d.warnings) std::printf("  warning: %s\n", w.c_str());
}

}  // namespace

void add_design_cell_command(CLI::App& app) {
  auto a = std::make_shared<DesignArgs>();
  CLI::App* c = app.add_subcommand("design-cell", "Pressure-cell size for a reading within ±tolerance of the mean");
  c->add_option("files", a->files, "wall force field CSV files")->check(CLI::ExistingFile);
  c->add_option("--from", a->from, "packing directory (a `granforce dem` or `import` output; refused unless complete)");
  c->add_option("--model", a->model, "force model from the generator table (uniform, qmodel, fitted, ...)");
  c->add_option("--param", a->params, "model option KEY=VALUE (e.g. C=1.8, preset=nu0.70)");
  c->add_option("--lx", a->lx, "model walls: extent in r_max")->capture_default_str();
  c->add_option("--ly", a->ly, "model walls: extent in r_max")->capture_default_str();
  c->add_option("--radius-ratio", a->radius_ratio, "model walls: r_max / r_min")->capture_default_str();
  c->add_option("--realisations", a->realisations, "model walls: number of walls")->capture_default_str();
  c->add_option("--tolerance", a->tolerance, "relative tolerance δ/μ_P")->capture_default_str();
  c->add_option("--confidence", a->confidence, "probability 1 - α")->capture_default_str();
  c->add_option("--r-min", a->r_min, "smallest cell radius R*")->capture_default_str();
  c->add_option("--r-max", a->r_max,
                "largest cell radius R* (default 10; on periodic walls 25, or half the shorter period if less)")
      ->each([a](const std::string&) { a->r_max_given = true; });
  c->add_option("--r-step", a->r_step, "radius step")->capture_default_str();
  c->add_option("--cells", a->cells, "estimator: paper or independent")->capture_default_str();
  c->add_option("--max-cells-per-wall", a->max_cells_per_wall,
                "paper cells: at most this many per wall, a seeded uniform subset of its centres (0: all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c->add_option("--bootstrap", a->bootstrap, "realisations of the interval model (>= 100; 0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c->add_option("--n-min", a->n_min, "power-law fit over radii with <n> >= n-min")->capture_default_str();
  c->add_option("--max-wall-fraction", a->max_wall_fraction, "flag cells larger than this fraction of a wall")
      ->capture_default_str();
  c->add_option("--seed", a->seed, "seed (interval realisations, cell selection, model walls)")
      ->capture_default_str()
      ->check(seed_check());
  c->add_option("--json", a->json, "also write the JSON summary here");
  c->add_option("--out", a->out, "output directory")->capture_default_str();
  c->callback([a] { run(*a); });
}

}  // namespace granforce::cli
