#include "dem/scene.h"

#include <cmath>
#include <fstream>

#include "src/errors.h"
#include "src/json_summary.h"

namespace granforce::dem {

Scene scene_from_options(const DemOptions& options) {
  validate_options(options);
  Scene s;
  s.options = options;
  const double r_min = options.r_max / options.radius_ratio;
  s.law = resolve_law(options.law, r_min, options.density);
  const Timestep ts = timestep_for(s.law, r_min, options.density, options.dt, options.dt_fraction);
  s.dt = ts.dt;
  // The deck relaxes by damped MD (LAMMPS's FIRE ignores granular walls), so the growth takes
  // granforce's damped-MD default.
  s.growth_steps = options.growth_steps > 0 ? options.growth_steps : 20000;
  s.wall_speed = options.wall_speed > 0 ? options.wall_speed : 0.05 * options.r_max / ts.contact_time;
  const Packing start = initial_packing(options);
  if (options.protocol == "growth") {
    s.walls = start.box;
  } else {
    double v = 0;
    for (Eigen::Index i = 0; i < start.size(); ++i) v += std::pow(start.radii[i], 3);
    const double L = std::cbrt(4.0 / 3.0 * M_PI * v / options.volume_fraction);
    const Eigen::Vector3d c = 0.5 * (start.box.lo + start.box.hi);
    s.walls.lo = c - Eigen::Vector3d::Constant(0.5 * L);
    s.walls.hi = c + Eigen::Vector3d::Constant(0.5 * L);
  }
  for (int w = 0; w < 6; ++w) s.wall_columns[w] = std::string("f_w") + kWallNames[w];
  return s;
}

void write_scene_json(const std::string& path, const Scene& s) {
  const DemOptions& o = s.options;
  Json j;
  j["format"] = "granforce-scene";
  j["version"] = 1;
  j["particles"] = o.particles;
  j["seed"] = o.seed;
  j["volume_fraction"] = o.volume_fraction;
  j["radius_ratio"] = o.radius_ratio;
  j["r_max"] = o.r_max;
  j["density"] = o.density;
  j["law"] = {{"law", s.law.law}, {"k", s.law.k}, {"gamma", s.law.gamma}, {"restitution", s.law.restitution}};
  j["protocol"] = o.protocol;
  j["relax"] = "md";
  j["growth_steps"] = s.growth_steps;
  j["lattice_fraction"] = o.lattice_fraction;
  j["wall_speed"] = s.wall_speed;
  j["dt"] = s.dt;
  j["epsilon"] = o.epsilon;
  j["max_steps"] = o.max_steps;
  j["skin"] = o.skin > 0 ? o.skin : 0.3 * o.r_max / o.radius_ratio;
  j["walls"] = {s.walls.lo.x(), s.walls.hi.x(), s.walls.lo.y(), s.walls.hi.y(), s.walls.lo.z(), s.walls.hi.z()};
  Json cols;
  for (int w = 0; w < 6; ++w) cols[kWallNames[w]] = s.wall_columns[w];
  j["wall_columns"] = cols;
  j["files"] = {{"deck", s.deck}, {"data", s.data}, {"dump", s.dump}};
  write_json(path, j);
}

Scene read_scene_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open for reading");
  Json j;
  try {
    j = Json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object() || j.value("format", "") != "granforce-scene")
    throw InputError(path + ": not a granforce scene (no \"format\": \"granforce-scene\"; written by `granforce export lammps`)");
  if (j.value("version", 0) != 1) throw InputError(path + ": scene version " + j["version"].dump() + " is not supported (1 is)");
  auto need = [&](const Json& obj, const char* key, const std::string& where) -> const Json& {
    if (!obj.contains(key)) throw InputError(path + ": " + where + "'" + key + "' is missing");
    return obj[key];
  };
  auto num = [&](const Json& obj, const char* key, const std::string& where = "") {
    const Json& v = need(obj, key, where);
    if (!v.is_number() || !std::isfinite(v.get<double>())) throw InputError(path + ": " + where + "'" + key + "' is not a finite number");
    return v.get<double>();
  };
  auto str = [&](const Json& obj, const char* key, const std::string& where = "") {
    const Json& v = need(obj, key, where);
    if (!v.is_string()) throw InputError(path + ": " + where + "'" + key + "' is not a string");
    return v.get<std::string>();
  };
  Scene s;
  DemOptions& o = s.options;
  o.particles = static_cast<long>(num(j, "particles"));
  if (!need(j, "seed", "").is_number_unsigned()) throw InputError(path + ": 'seed' is not a whole number >= 0");
  o.seed = j["seed"].get<std::uint64_t>();
  o.volume_fraction = num(j, "volume_fraction");
  o.radius_ratio = num(j, "radius_ratio");
  o.r_max = num(j, "r_max");
  o.density = num(j, "density");
  const Json& law = need(j, "law", "");
  s.law.law = str(law, "law", "law.");
  s.law.k = num(law, "k", "law.");
  s.law.gamma = num(law, "gamma", "law.");
  s.law.restitution = num(law, "restitution", "law.");
  if (s.law.law != "lsd" && s.law.law != "hertz" && s.law.law != "hysteretic")
    throw InputError(path + ": law.'law' is '" + s.law.law + "', not lsd, hertz or hysteretic");
  if (!(s.law.k > 0)) throw InputError(path + ": law.'k' must be > 0");
  o.law = s.law;
  o.protocol = str(j, "protocol");
  s.growth_steps = static_cast<long>(num(j, "growth_steps"));
  o.lattice_fraction = num(j, "lattice_fraction");
  s.wall_speed = num(j, "wall_speed");
  s.dt = num(j, "dt");
  o.epsilon = num(j, "epsilon");
  o.max_steps = static_cast<long>(num(j, "max_steps"));
  o.skin = num(j, "skin");
  const Json& w = need(j, "walls", "");
  if (!w.is_array() || w.size() != 6) throw InputError(path + ": 'walls' must be [xlo, xhi, ylo, yhi, zlo, zhi]");
  for (int a = 0; a < 3; ++a) {
    if (!w[2 * a].is_number() || !w[2 * a + 1].is_number()) throw InputError(path + ": 'walls' must hold six numbers");
    s.walls.lo[a] = w[2 * a].get<double>();
    s.walls.hi[a] = w[2 * a + 1].get<double>();
    if (!(s.walls.lo[a] < s.walls.hi[a])) throw InputError(path + ": 'walls': lo must be below hi on axis " + std::string(1, "xyz"[a]));
  }
  const Json& cols = need(j, "wall_columns", "");
  for (int k = 0; k < 6; ++k) s.wall_columns[k] = str(cols, kWallNames[k], "wall_columns.");
  const Json& files = need(j, "files", "");
  s.deck = str(files, "deck", "files.");
  s.data = str(files, "data", "files.");
  s.dump = str(files, "dump", "files.");
  return s;
}

}  // namespace granforce::dem
