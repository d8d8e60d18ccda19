// `granforce dem`: a static frictionless polydisperse packing in a walled cube and its six wall
// force fields (dem/make_packing.h has the protocol).
#include <array>
#include <cstdio>
#include <memory>
#include <ostream>

#include "dem/contact_law_table.h"
#include "dem/make_packing.h"
#include "dem/output.h"
#include "src/atomic_file.h"
#include "src/cli/commands.h"
#include "src/cli/dem_options.h"
#include "src/errors.h"
#include "src/field_csv.h"
#include "src/json_summary.h"

namespace granforce::cli {

void add_dem_command(CLI::App& app) {
  auto opt = std::make_shared<dem::DemOptions>();
  auto out = std::make_shared<std::string>();
  auto json_path = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  auto write_data = std::make_shared<bool>(false);
  auto box = std::make_shared<std::string>();
  auto periodic = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("dem", "Make a static frictionless packing in a walled cube and its six wall force fields");
  add_scene_options(c, *opt);
  c->add_option("--relax", opt->relax, "relaxation: md (damped velocity Verlet) | fire (FIRE 2.0)")->capture_default_str();
  c->add_option("--threads", opt->threads, "OpenMP threads")->capture_default_str();
  c->add_option("--residual", opt->residual, "FIRE: also force-balance residual <= this (0: off)")->capture_default_str();
  c->add_option("--out", *out, "output directory")->required();
  c->add_option("--json", *json_path, "summary path (default DIR/summary.json)");
  c->add_flag("--lammps-data", *write_data, "also write the initial configuration as DIR/initial.data (LAMMPS)");
  c->add_flag("--quiet", *quiet, "no progress on stderr");
  c->add_option("--box", *box, "cuboid LX,LY,LZ in units of --r-max (N from box and ν unless --particles is given; then the box keeps this shape)");
  c->add_option("--periodic", *periodic, "xy: periodic along x and y, walls only at z0 and z1");
  c->add_option("--trace-ke", opt->trace_steps, "write Ekin after each of the first N steps to DIR/ke-trace.csv");
  c->callback([c, opt, out, json_path, quiet, write_data, box, periodic] {
    const std::string dir = *out;
    if (!box->empty()) {
      std::array<double, 3> l{};
      char tail = 0;
      if (std::sscanf(box->c_str(), "%lf,%lf,%lf%c", &l[0], &l[1], &l[2], &tail) != 3)
        throw InputError("--box: expected LX,LY,LZ (three numbers), got '" + *box + "'");
      opt->box = l;
      if (c->count("--particles") == 0) opt->particles = 0;  // from the box and ν
    }
    if (!periodic->empty()) {
      if (*periodic != "xy") throw InputError("--periodic: only 'xy' is supported, got '" + *periodic + "'");
      opt->periodic_xy = true;
    }
    opt->failure_dump = dir + "/last-good.dump";
    opt->progress = !*quiet;
    // Options validated and the law resolved once; then unwritable output is reported before any
    // work starts.
    const dem::RunPlan plan = dem::plan_run(*opt);
    dem::prepare_output_directory(dir);
    if (*write_data) dem::write_lammps_data(dir + "/initial.data", dem::initial_packing(plan));
    dem::ProgressFn progress;
    if (!*quiet) progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    const dem::DemResult res = dem::make_packing(plan, progress);
    // A periodic box has walls only at z0 and z1.
    for (int w = opt->periodic_xy ? 4 : 0; w < 6; ++w)
      write_field_csv(dir + "/wall-" + dem::kWallNames[w] + ".csv", res.walls[w]);
    auto meta = res.walls[4].provenance.parameters;
    meta.erase("wall");
    meta.erase("wall_axes");
    meta["source"] = "dem";
    meta["seed"] = std::to_string(opt->seed);
    dem::write_contacts_csv(dir + "/contacts.csv", res.contacts, meta);
    dem::write_lammps_dump(dir + "/packing.dump", res.packing, res.stats.steps);
    if (!res.ekin_trace.empty())
      write_atomically(dir + "/ke-trace.csv", [&](std::ostream& o) {
        o << "# seed = " << opt->seed << "\nstep,ekin\n";
        char buf[40];
        for (std::size_t k = 0; k < res.ekin_trace.size(); ++k) {
          std::snprintf(buf, sizeof buf, "%.17g", res.ekin_trace[k]);
          o << k + 1 << ',' << buf << '\n';
        }
      });
    dem::write_vtk(dir + "/packing.vtk", res.packing);
    Json j = summary_head("dem");
    Json in;
    in["particles"] = plan.opt.particles;
    in["volume_fraction"] = opt->volume_fraction;
    in["radius_ratio"] = opt->radius_ratio;
    in["r_max"] = opt->r_max;
    in["law"] = res.packing.law.law;
    for (const dem::LawParam& q : plan.row->params(res.packing.law)) in[q.input] = q.value;
    in["gamma"] = res.packing.law.gamma;
    in["restitution"] = opt->law.restitution;
    in["protocol"] = opt->protocol;
    in["pressure"] = opt->pressure;
    in["relax"] = opt->relax;
    in["seed"] = opt->seed;
    in["threads"] = opt->threads;
    in["epsilon"] = opt->epsilon;
    in["residual"] = opt->residual;
    if (!box->empty()) in["box"] = {opt->box[0], opt->box[1], opt->box[2]};
    if (opt->periodic_xy) in["periodic"] = "xy";
    j["inputs"] = in;
    j["results"] = dem::stats_to_json(res.stats);
    const auto& s = res.stats;
    for (const char* k : {"particles", "volume_fraction", "ekin_over_epot", "steps", "wall_seconds",
                          "particle_steps_per_second", "mean_coordination", "rattlers", "bulk_pressure",
                          "force_balance_residual"})
      j[k] = j["results"][k];
    j["wall_pressure"] = j["results"]["wall_pressure"];
    write_json(json_path->empty() ? dir + "/summary.json" : *json_path, j);
    std::fprintf(stderr,
                 "dem: %s after %ld steps (%s): nu = %.5f, Ekin/Epot = %.3g, residual = %.3g, z = %.3f, "
                 "%ld rattlers, %.3g s, %.3g particle-steps/s\n",
                 s.converged ? "static" : "NOT static", s.steps, s.relax.c_str(), s.volume_fraction, s.ekin_over_epot,
                 s.force_balance_residual, s.mean_coordination, s.rattlers, s.wall_seconds,
                 s.particle_steps_per_second);
  });
}

}  // namespace granforce::cli
