// DEM packings for the studies, made once and reused.
//
// Why here: making a packing needs dem/, and src/ and models/ must not depend on dem/; the studies
// layer is the one place that sees both, so this header-only helper lives beside the studies.
//
// A packing of options O is kept in DIR/dem-<tag>/ as the files `granforce dem` writes (wall-*.csv,
// contacts.csv, summary.json with volume_fraction, so `granforce fit-table` reads the directory
// too). It is reused when DIR/dem-<tag>/summary.json exists and its "study_inputs" equal O's (every
// option that changes the packing); otherwise it is made again and the old files replaced.
#pragma once

#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dem/make_packing.h"
#include "dem/output.h"
#include "src/errors.h"
#include "src/field_csv.h"
#include "src/json_summary.h"

namespace granforce::studies {

struct StudyPacking {
  std::string dir;
  bool reused = false;
  std::vector<WallForceField> walls;  // x0, x1, y0, y1, z0, z1
  std::vector<std::string> files;     // their CSVs (generators' "{layout}")
  Eigen::Matrix3Xd contact_points, contact_normals;  // bulk contacts (box coordinates)
  Eigen::VectorXd contact_forces;
  Eigen::Vector3d box_lo = Eigen::Vector3d::Zero(), box_hi = Eigen::Vector3d::Zero();
  double volume_fraction = 0;
  long particles = 0;  // from summary.json (0 when it does not say)
  Json dem_summary;  // the DEM's statistics (stats_to_json)
};

// Every option that changes the packing (threads change only the speed... and the summation order
// of forces, so they are part of the key too: same seed and threads, same bytes).
inline Json packing_key(const dem::DemOptions& o) {
  return Json{{"particles", o.particles},   {"volume_fraction", o.volume_fraction}, {"radius_ratio", o.radius_ratio},
              {"r_max", o.r_max},           {"density", o.density},                 {"law", o.law.law},
              {"k", o.law.k},               {"k2", o.law.k2},                       {"gamma", o.law.gamma},
              {"restitution", o.law.restitution}, {"protocol", o.protocol},         {"relax", o.relax},
              {"seed", o.seed},             {"threads", o.threads},                 {"epsilon", o.epsilon},
              {"residual", o.residual},     {"dt", o.dt},                           {"dt_fraction", o.dt_fraction},
              {"growth_steps", o.growth_steps}, {"pressure", o.pressure},
              {"engine", 2}};  // bump when the DEM engine changes its trajectories
}

// "dem-N8000-nu0.68-lsd-s1"
inline std::string packing_tag(const dem::DemOptions& o) {
  char b[160];
  std::snprintf(b, sizeof b, "dem-N%ld-nu%.3f-%s-%s-s%llu", o.particles, o.volume_fraction, o.law.law.c_str(),
                o.relax.c_str(), static_cast<unsigned long long>(o.seed));
  return b;
}

// contacts.csv as written by dem::write_contacts_csv: "# key = value" lines, the header
// i,j,px,py,pz,nx,ny,nz,force, then one contact a line.
inline void read_contacts_csv(const std::string& path, StudyPacking& p) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::string line;
  std::vector<double> v;
  long lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line.rfind("i,j,px,py,pz,nx,ny,nz,force", 0) != 0) throw InputError(path + ":" + std::to_string(lineno) + ": unexpected header");
      header = true;
      continue;
    }
    std::stringstream ss(line);
    std::string cell;
    int k = 0;
    double row[9];
    while (std::getline(ss, cell, ',') && k < 9) {
      try {
        row[k++] = std::stod(cell);
      } catch (const std::exception&) {
        throw InputError(path + ":" + std::to_string(lineno) + ": not a number: " + cell);
      }
    }
    if (k != 9) throw InputError(path + ":" + std::to_string(lineno) + ": expected 9 fields");
    v.insert(v.end(), row, row + 9);
  }
  const Eigen::Index m = static_cast<Eigen::Index>(v.size() / 9);
  p.contact_points.resize(3, m);
  p.contact_normals.resize(3, m);
  p.contact_forces.resize(m);
  for (Eigen::Index c = 0; c < m; ++c) {
    const double* r = &v[static_cast<size_t>(c) * 9];
    p.contact_points.col(c) << r[2], r[3], r[4];
    p.contact_normals.col(c) << r[5], r[6], r[7];
    p.contact_forces[c] = r[8];
  }
}

inline StudyPacking load_packing_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  StudyPacking p;
  p.dir = dir;
  std::ifstream js((fs::path(dir) / "summary.json").string());
  if (!js) throw InputError(dir + "/summary.json: cannot open");
  const Json j = Json::parse(js, nullptr, false);
  if (j.is_discarded()) throw InputError(dir + "/summary.json: not JSON");
  if (j.contains("volume_fraction")) p.volume_fraction = j["volume_fraction"].get<double>();
  if (j.contains("particles")) p.particles = j["particles"].get<long>();
  if (j.contains("dem")) p.dem_summary = j["dem"];
  if (j.contains("box")) {
    for (int a = 0; a < 3; ++a) {
      p.box_lo[a] = j["box"]["lo"][static_cast<size_t>(a)].get<double>();
      p.box_hi[a] = j["box"]["hi"][static_cast<size_t>(a)].get<double>();
    }
  }
  for (const char* w : dem::kWallNames) p.files.push_back((fs::path(dir) / (std::string("wall-") + w + ".csv")).string());
  p.walls = read_field_csvs(p.files);
  if (fs::exists(fs::path(dir) / "contacts.csv")) read_contacts_csv((fs::path(dir) / "contacts.csv").string(), p);
  return p;
}

inline bool packing_cached(const std::string& dir, const Json& key) {
  std::ifstream js(dir + "/summary.json");
  if (!js) return false;
  const Json j = Json::parse(js, nullptr, false);
  return !j.is_discarded() && j.contains("study_inputs") && j["study_inputs"] == key;
}

// The packing of `o` under parent/<tag>: reused if cached with the same options, else made
// (progress on stderr) and written.
inline StudyPacking study_packing(const std::string& parent, dem::DemOptions o) {
  namespace fs = std::filesystem;
  const std::string dir = (fs::path(parent) / packing_tag(o)).string();
  const Json key = packing_key(o);
  if (packing_cached(dir, key)) {
    std::fprintf(stderr, "packing: reusing %s\n", dir.c_str());
    StudyPacking p = load_packing_dir(dir);
    p.reused = true;
    return p;
  }
  dem::validate_options(o);
  dem::prepare_output_directory(dir);
  std::fprintf(stderr, "packing: making %s (N = %ld, nu = %.3f, %s, %s)\n", dir.c_str(), o.particles,
               o.volume_fraction, o.law.law.c_str(), o.relax.c_str());
  o.failure_dump = dir + "/last-good.dump";
  const dem::DemResult res = dem::make_packing(o, [](const std::string& l) { std::fprintf(stderr, "  %s\n", l.c_str()); });
  if (!res.stats.converged)
    throw NumericalError(dir + ": the DEM did not reach a static state (Ekin/Epot = " +
                         std::to_string(res.stats.ekin_over_epot) + ")");
  for (int w = 0; w < 6; ++w) write_field_csv(dir + "/wall-" + dem::kWallNames[w] + ".csv", res.walls[w]);
  auto meta = res.walls[0].provenance.parameters;
  meta.erase("wall");
  meta.erase("wall_axes");
  meta["source"] = "dem";
  meta["seed"] = std::to_string(o.seed);
  dem::write_contacts_csv(dir + "/contacts.csv", res.contacts, meta);
  Json j = summary_head("study-packing");
  j["study_inputs"] = key;
  j["volume_fraction"] = res.stats.volume_fraction;
  j["particles"] = res.stats.particles;
  j["box"] = {{"lo", {res.packing.box.lo.x(), res.packing.box.lo.y(), res.packing.box.lo.z()}},
              {"hi", {res.packing.box.hi.x(), res.packing.box.hi.y(), res.packing.box.hi.z()}}};
  j["dem"] = dem::stats_to_json(res.stats);
  // Written last: a packing without summary.json is never reused.
  write_json(dir + "/summary.json", j);
  return load_packing_dir(dir);
}

}  // namespace granforce::studies
