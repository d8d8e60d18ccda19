// DEM packings for the studies, made once and reused.
//
// Why here: making a packing needs dem/, and src/ and models/ must not depend on dem/; the studies
// layer is the one place that sees both, so this header-only helper lives beside the studies.
//
// A packing of options O is kept in DIR/<packing_tag(O)>/ as a packing directory
// (dem/packing_dir.h: the files `granforce dem` writes, dump and VTK included, swapped in as one
// set). It is reused when that directory is complete (its manifest matches) and its "inputs"
// equal packing_key(O); otherwise it is made again and replaced as a whole.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "dem/make_packing.h"
#include "dem/packing_dir.h"
#include "src/errors.h"
#include "src/output_set.h"

namespace granforce::studies {

using StudyPacking = dem::PackingDir;
using dem::packing_key;
using dem::packing_tag;

inline StudyPacking load_packing_dir(const std::string& dir) { return dem::read_packing_dir(dir); }

// The packing of `o` under parent/<tag>: reused if complete and made with the same options, else
// made (progress on stderr) and written.
inline StudyPacking study_packing(const std::string& parent, dem::DemOptions o) {
  namespace fs = std::filesystem;
  const std::string dir = (fs::path(parent) / packing_tag(o)).string();
  const Json key = packing_key(o);
  if (dem::packing_dir_matches(dir, key)) {
    std::fprintf(stderr, "packing: reusing %s\n", dir.c_str());
    StudyPacking p = load_packing_dir(dir);
    p.reused = true;
    return p;
  }
  dem::validate_options(o);
  OutputSet set("packing directory", dir, /*owned=*/true);
  std::fprintf(stderr, "packing: making %s (N = %ld, nu = %.3f, %s, %s)\n", dir.c_str(), o.particles, o.volume_fraction,
               o.law.law.c_str(), o.relax.c_str());
  o.failure_dump = set.path("last-good.dump");
  dem::DemResult res;
  try {
    res = dem::make_packing(o, [](const std::string& l) { std::fprintf(stderr, "  %s\n", l.c_str()); });
  } catch (const NumericalError& e) {
    if (fs::exists(o.failure_dump)) set.commit_failure(e.what());
    throw;
  }
  if (!res.stats.converged)
    throw NumericalError(
        dir + ": the DEM did not reach a static state (Ekin/Epot = " + std::to_string(res.stats.ekin_over_epot) + ")");
  set.commit(dem::write_packing_files(set, o, res, "study-packing"));
  return load_packing_dir(dir);
}

// The main job's periodic slab (scripts/main_job.sh says why this size): `granforce dem --box
// 100,100,12 --periodic xy --volume-fraction 0.68 --seed S`, N from the box, kept under parent/.
inline StudyPacking main_job_slab(const std::string& parent, std::uint64_t seed, int threads) {
  dem::DemOptions o;
  o.box = {100, 100, 12};
  o.periodic_xy = true;
  o.particles = 0;  // from the box
  o.volume_fraction = 0.68;
  o.seed = seed;
  o.threads = threads > 0 ? threads : 2;
  o = dem::plan_run(o).opt;  // N from the box, as `granforce dem --box` takes it
  return study_packing(parent, o);
}

}  // namespace granforce::studies
