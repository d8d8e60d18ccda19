// granforce design-cell: the pressure-cell size for a reading within ±tolerance of the mean with a
// given confidence, from measured walls (files or --from DIR) or a force model on RSA layouts.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "models/generator_table.h"
#include "models/rsa_layout.h"
#include "src/analysis_json.h"
#include "src/atomic_file.h"
#include "src/cell_design.h"
#include "src/cli/commands.h"
#include "src/errors.h"
#include "src/field_csv.h"
#include "src/figures.h"
#include "src/json_summary.h"

namespace granforce::cli {
namespace {

namespace fs = std::filesystem;

struct DesignArgs {
  std::vector<std::string> files;
  std::string from, model;
  std::vector<std::string> params;
  double lx = 80, ly = 80, radius_ratio = 2;
  int realisations = 10;
  double tolerance = 0.05, confidence = 0.95;
  double r_min = 1, r_max = 10, r_step = 0.25;
  std::string cells = "paper";
  int bootstrap = 1000;
  std::uint64_t seed = 1;
  std::string json, out = "design";
};

std::vector<std::string> files_in(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError("--from " + dir + ": not a directory");
  std::vector<std::string> walls, any;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    if (e.path().extension() != ".csv") continue;
    if (name.rfind("wall-", 0) == 0) walls.push_back(e.path().string());
    any.push_back(e.path().string());
  }
  auto& use = walls.empty() ? any : walls;
  std::sort(use.begin(), use.end());
  if (use.empty()) throw InputError("--from " + dir + ": no wall field CSV files (wall-*.csv or *.csv)");
  return use;
}

// Model fields: realisation k takes its layout from stream 2k and its forces from stream 2k+1 of
// the seed, as `granforce generate` does, so `generate --seed S --realisations K` gives the same walls.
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
  RsaOptions rsa;
  rsa.lx = a.lx;
  rsa.ly = a.ly;
  rsa.radius_ratio = a.radius_ratio;
  std::vector<WallForceField> out;
  for (int k = 0; k < a.realisations; ++k) {
    Rng lrng = make_stream(a.seed, 2 * static_cast<std::uint64_t>(k));
    Rng frng = make_stream(a.seed, 2 * static_cast<std::uint64_t>(k) + 1);
    out.push_back(gen->sample(rsa_layout(rsa, lrng), frng));
  }
  return out;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "inf";
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

void run(const DesignArgs& a) {
  const int sources = !a.files.empty() + !a.from.empty() + !a.model.empty();
  if (sources != 1) throw InputError("give exactly one of: wall files, --from DIR, --model NAME");
  ensure_directory(a.out);
  std::vector<std::string> files = a.files;
  if (!a.from.empty()) files = files_in(a.from);
  const auto walls = a.model.empty() ? read_field_csvs(files) : model_fields(a);
  DesignOptions opt;
  opt.tolerance = a.tolerance;
  opt.confidence = a.confidence;
  opt.cells.r_min = a.r_min;
  opt.cells.r_max = a.r_max;
  opt.cells.r_step = a.r_step;
  opt.cells.cells = parse_cell_estimator(a.cells);
  opt.bootstrap = a.bootstrap;
  opt.seed = a.seed;
  const CellDesign d = design_cell(walls, opt);

  const std::string csv = (fs::path(a.out) / "design.csv").string();
  write_atomically(csv, [&](std::ostream& o) {
    o << "r_star,cells,mean_n,coverage,delta_rel\n";
    for (const auto& r : d.radii)
      o << r.r_star << ',' << r.cells << ',' << r.mean_n << ',' << r.coverage << ',' << r.delta_rel << '\n';
  });
  Json j = design_to_json(a.model.empty() ? Json(files)
                                          : Json{{"model", a.model}, {"params", a.params}, {"lx", a.lx}, {"ly", a.ly},
                                                 {"radius_ratio", a.radius_ratio}, {"realisations", a.realisations}},
                          opt, d);
  write_json((fs::path(a.out) / "summary.json").string(), j);
  if (!a.json.empty()) write_json(a.json, j);

  render_figure(a.out, "design", "set datafile separator ','\nset xlabel 'R^* = R / r_{max}'\n"
                "set ylabel 'fraction of cells within ±" + num(100 * a.tolerance) + " % of μ_P'\n"
                "set key bottom right\nset yrange [0:1]\n"
                "plot 'design.csv' skip 1 using 1:4 with linespoints pt 7 title 'measured coverage', " +
                num(a.confidence) + " with lines dt 2 title 'confidence " + num(a.confidence) + "'",
                700, 500);

  std::printf("pressure cell for ±%g %% of the mean pressure with probability %g (%s cells):\n",
              100 * a.tolerance, a.confidence, a.cells.c_str());
  std::printf("  %-44s %10s %22s %10s %22s\n", "method", "n", "95% CI", "R*", "95% CI");
  for (const DesignAnswer* x : {&d.direct, &d.power_law, &d.clt})
    std::printf("  %-44s %10s %22s %10s %22s %s\n", x->method.c_str(), num(x->n).c_str(),
                ("[" + num(x->n_low) + ", " + num(x->n_high) + "]").c_str(), num(x->r_star).c_str(),
                ("[" + num(x->r_star_low) + ", " + num(x->r_star_high) + "]").c_str(), x->note.c_str());
  std::printf("  measured exponent s = %.3f [%.3f, %.3f] (CLT: -2); intervals: bootstrap over %ld %s\n",
              d.exponent, d.exponent_low, d.exponent_high, d.units, d.resampling.c_str());
}

}  // namespace

void add_design_cell_command(CLI::App& app) {
  auto a = std::make_shared<DesignArgs>();
  CLI::App* c = app.add_subcommand("design-cell", "Pressure-cell size for a reading within ±tolerance of the mean");
  c->add_option("files", a->files, "wall force field CSV files")->check(CLI::ExistingFile);
  c->add_option("--from", a->from, "directory of wall fields (wall-*.csv, e.g. a `granforce dem` output)");
  c->add_option("--model", a->model, "force model from the generator table (uniform, qmodel, fitted, ...)");
  c->add_option("--param", a->params, "model option KEY=VALUE (e.g. C=1.8, preset=nu0.70)");
  c->add_option("--lx", a->lx, "model walls: extent in r_max")->capture_default_str();
  c->add_option("--ly", a->ly, "model walls: extent in r_max")->capture_default_str();
  c->add_option("--radius-ratio", a->radius_ratio, "model walls: r_max / r_min")->capture_default_str();
  c->add_option("--realisations", a->realisations, "model walls: number of walls")->capture_default_str();
  c->add_option("--tolerance", a->tolerance, "relative tolerance δ/μ_P")->capture_default_str();
  c->add_option("--confidence", a->confidence, "probability 1 - α")->capture_default_str();
  c->add_option("--r-min", a->r_min, "smallest cell radius R*")->capture_default_str();
  c->add_option("--r-max", a->r_max, "largest cell radius R*")->capture_default_str();
  c->add_option("--r-step", a->r_step, "radius step")->capture_default_str();
  c->add_option("--cells", a->cells, "estimator: paper or independent")->capture_default_str();
  c->add_option("--bootstrap", a->bootstrap, "bootstrap resamples")->capture_default_str();
  c->add_option("--seed", a->seed, "seed (bootstrap, cell selection, model walls)")->capture_default_str();
  c->add_option("--json", a->json, "also write the JSON summary here");
  c->add_option("--out", a->out, "output directory")->capture_default_str();
  c->callback([a] { run(*a); });
}

}  // namespace granforce::cli
