// `granforce dem`: a static frictionless polydisperse packing in a walled cube and its six wall
// force fields (dem/make_packing.h has the protocol).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>

#include "dem/make_packing.h"
#include "dem/output.h"
#include "dem/packing_dir.h"
#include "src/cli/commands.h"
#include "src/cli/options.h"
#include "src/errors.h"
#include "src/field_csv.h"
#include "src/json_summary.h"
#include "src/output_set.h"

namespace granforce::cli {

void add_dem_command(CLI::App& app) {
  auto opt = std::make_shared<dem::DemOptions>();
  auto out = std::make_shared<std::string>();
  auto json_path = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  auto write_data = std::make_shared<bool>(false);
  auto print_tag = std::make_shared<bool>(false);
  CLI::App* c = app.add_subcommand("dem", "Make a static frictionless packing in a walled cube and its six wall force fields");
  c->add_option("--particles", opt->particles, "number of spheres N")->capture_default_str();
  c->add_option("--volume-fraction", opt->volume_fraction, "target volume fraction ν in (0, 0.9)")->capture_default_str();
  c->add_option("--radius-ratio", opt->radius_ratio, "r_max / r_min (radii uniform in [r_min, r_max])")->capture_default_str();
  c->add_option("--r-max", opt->r_max, "largest radius")->capture_default_str();
  c->add_option("--law", opt->law.law, "contact law: lsd | hertz | hysteretic")->capture_default_str();
  c->add_option("--kn", opt->law.k, "stiffness k (hysteretic: loading k1)")->capture_default_str();
  c->add_option("--k2", opt->law.k2, "hysteretic unloading stiffness")->capture_default_str();
  c->add_option("--gamma", opt->law.gamma, "damping coefficient; < 0: from --restitution for the smallest pair")->capture_default_str();
  c->add_option("--restitution", opt->law.restitution, "restitution coefficient of the smallest pair")->capture_default_str();
  c->add_option("--protocol", opt->protocol, "compression: growth | pressure")->capture_default_str();
  c->add_option("--pressure", opt->pressure, "pressure protocol: servo target pressure (0: move walls to L(ν))")->capture_default_str();
  c->add_option("--relax", opt->relax, "relaxation: md (damped velocity Verlet) | fire (FIRE 2.0)")->capture_default_str();
  c->add_option("--seed", opt->seed, "master seed")->capture_default_str()->check(seed_check());
  c->add_option("--threads", opt->threads, "OpenMP threads")->capture_default_str();
  c->add_option("--epsilon", opt->epsilon, "static when Ekin/Epot <= epsilon")->capture_default_str();
  c->add_option("--residual", opt->residual, "FIRE: also force-balance residual <= this (0: off)")->capture_default_str();
  c->add_option("--dt", opt->dt, "timestep (default t_c/50 of the smallest pair)");
  c->add_option("--dt-fraction", opt->dt_fraction, "default dt = t_c / this")->capture_default_str();
  c->add_flag("--allow-unstable", opt->allow_unstable, "accept a timestep past the stability limit");
  c->add_option("--skin", opt->skin, "Verlet skin (default 0.3 r_min)");
  c->add_option("--growth-steps", opt->growth_steps, "growth protocol: steps of growth (default 20000 md, 2500 fire)");
  c->add_option("--wall-speed", opt->wall_speed, "pressure protocol: wall speed (default 0.05 r_max/t_c)");
  c->add_option("--max-steps", opt->max_steps, "give up after this many steps")->capture_default_str();
  c->add_option("--out", *out, "output directory (replaced as a whole)");
  c->add_option("--json", *json_path, "summary path (default DIR/summary.json)");
  c->add_flag("--lammps-data", *write_data, "also write the initial configuration as DIR/initial.data (LAMMPS)");
  c->add_flag("--quiet", *quiet, "no progress on stderr");
  c->add_option("--trace-ke", opt->trace_steps, "write Ekin after each of the first N steps to DIR/ke-trace.csv");
  c->add_flag("--print-tag", *print_tag, "print the packing's directory name (the studies' cache) and exit");
  c->callback([opt, out, json_path, quiet, write_data, print_tag] {
    dem::validate_options(*opt);
    if (*print_tag) {
      std::printf("%s\n", dem::packing_tag(*opt).c_str());
      return;
    }
    if (out->empty()) throw InputError("--out: required (the output directory)");
    // Every output path is checked before any work starts; the set is swapped in as a whole.
    OutputSet set("--out", *out);
    if (!json_path->empty()) set.check_extra("--json", *json_path);
    if (*write_data) dem::write_lammps_data(set.path("initial.data"), dem::initial_packing(*opt));
    opt->failure_dump = set.path("last-good.dump");
    opt->progress = !*quiet;
    dem::ProgressFn progress;
    if (!*quiet) progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    dem::DemResult res;
    try {
      res = dem::make_packing(*opt, progress);
    } catch (const NumericalError& e) {
      // The last good state is the failed run's evidence: it becomes the set, marked failed.
      if (std::filesystem::exists(opt->failure_dump)) set.commit_failure(e.what());
      throw;
    }
    Json j = dem::write_packing_files(set, *opt, res, "dem");
    if (!res.ekin_trace.empty())
      set.write("ke-trace.csv", [&](std::ostream& o) {
        o << "# seed = " << opt->seed << "\nstep,ekin\n";
        char buf[40];
        for (std::size_t k = 0; k < res.ekin_trace.size(); ++k) {
          std::snprintf(buf, sizeof buf, "%.17g", res.ekin_trace[k]);
          o << k + 1 << ',' << buf << '\n';
        }
      });
    set.commit(j);
    const auto& s = res.stats;
    std::fprintf(stderr,
                 "dem: %s after %ld steps (%s): nu = %.5f, Ekin/Epot = %.3g, residual = %.3g, z = %.3f, "
                 "%ld rattlers, %.3g s, %.3g particle-steps/s\n",
                 s.converged ? "static" : "NOT static", s.steps, s.relax.c_str(), s.volume_fraction, s.ekin_over_epot,
                 s.force_balance_residual, s.mean_coordination, s.rattlers, s.wall_seconds,
                 s.particle_steps_per_second);
  });
}

}  // namespace granforce::cli
