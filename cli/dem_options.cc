#include "cli/dem_options.h"

#include <array>
#include <cstdio>

#include "dem/contact_law_table.h"
#include "command_line/option_checks.h"
#include "src/errors.h"
#include "src/text.h"

namespace granforce::cli {

void add_scene_options(CLI::App* c, dem::DemOptions& o) {
  c->add_option("--particles", o.particles, "number of spheres N")->capture_default_str();
  c->add_option("--volume-fraction", o.volume_fraction, "target volume fraction ν in (0, 0.9)")->capture_default_str();
  c->add_option("--radius-ratio", o.radius_ratio, "r_max / r_min (radii uniform in [r_min, r_max])")
      ->capture_default_str();
  c->add_option("--r-max", o.r_max, "largest radius")->capture_default_str();
  c->add_option("--law", o.law.law, "contact law: " + dem::law_names(" | "))->capture_default_str();
  c->add_option("--kn", o.law.k, "stiffness k (hysteretic: loading k1)")->capture_default_str();
  c->add_option("--k2", o.law.k2, "hysteretic unloading stiffness")->capture_default_str();
  c->add_option("--gamma", o.law.gamma, "damping coefficient; < 0: from --restitution for the smallest pair")
      ->capture_default_str();
  c->add_option("--restitution", o.law.restitution, "restitution coefficient of the smallest pair")
      ->capture_default_str();
  c->add_option("--protocol", o.protocol, "compression: growth | pressure")->capture_default_str();
  c->add_option("--pressure", o.pressure, "pressure protocol: servo target pressure (0: move walls to L(ν))")
      ->capture_default_str();
  c->add_option("--seed", o.seed, "master seed")->capture_default_str()->check(seed_check());
  c->add_option("--epsilon", o.epsilon, "static when Ekin/Epot <= epsilon")->capture_default_str();
  c->add_option("--dt", o.dt, "timestep (default t_c/50 of the smallest pair)");
  c->add_option("--dt-fraction", o.dt_fraction, "default dt = t_c / this")->capture_default_str();
  c->add_flag("--allow-unstable", o.allow_unstable, "accept a timestep past the stability limit");
  c->add_option("--skin", o.skin, "Verlet skin (default 0.3 r_min)");
  c->add_option("--growth-steps", o.growth_steps,
                "growth protocol: steps of growth (default 2500 fire, 500 lbfgs, 20000 md, times (ratio/2)^1.5 beyond ratio 2)");
  c->add_option("--wall-speed", o.wall_speed, "pressure protocol: wall speed (default 0.05 r_max/t_c)");
  c->add_option("--max-steps", o.max_steps, "give up after this many steps")->capture_default_str();
  c->add_option_function<std::string>(
      "--box",
      [&o](const std::string& text) {
        std::array<double, 3> l{};
        std::string_view rest(text);
        for (int k = 0; k < 3; ++k) {
          const std::size_t comma = k < 2 ? rest.find(',') : std::string_view::npos;
          const auto v = parse_finite(rest.substr(0, comma));
          if (!v || (k < 2 && comma == std::string_view::npos))
            throw InputError("--box: expected LX,LY,LZ (three numbers), got '" + text + "'");
          l[k] = *v;
          rest = k < 2 ? rest.substr(comma + 1) : std::string_view();
        }
        o.box = l;
      },
      "cuboid LX,LY,LZ in units of --r-max (N from box and ν unless --particles is given; then the box keeps this "
      "shape)");
  c->add_option_function<std::string>(
      "--periodic",
      [&o](const std::string& text) {
        if (text != "xy") throw InputError("--periodic: only 'xy' is supported, got '" + text + "'");
        o.periodic_xy = true;
      },
      "xy: periodic along x and y, walls only at z0 and z1");
}

void finish_scene_options(const CLI::App* c, dem::DemOptions& o) {
  if (c->count("--box") > 0 && c->count("--particles") == 0) o.particles = 0;  // from the box and ν
}

}  // namespace granforce::cli
