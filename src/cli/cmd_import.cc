// `granforce import lammps DUMP --kn K --walls xlo,xhi,ylo,yhi,zlo,zhi --out DIR`: six wall fields
// from a LAMMPS/LIGGGHTS dump of a packing in a walled box (LSD elastic force k·δ).
#include <cstdio>
#include <memory>

#include "dem/lammps_import.h"
#include "dem/make_packing.h"
#include "dem/output.h"
#include "dem/packing_dir.h"
#include "src/atomic_file.h"
#include "src/cli/commands.h"
#include "src/cli/options.h"
#include "src/errors.h"
#include "src/field_csv.h"
#include "src/json_summary.h"

namespace granforce::cli {

void add_import_command(CLI::App& app) {
  CLI::App* imp = app.add_subcommand("import", "Import packings made by other codes");
  imp->require_subcommand(1);
  struct Args {
    std::string dump, walls, out;
    double kn = 0;
    std::uint64_t seed = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = imp->add_subcommand("lammps", "Six wall fields from a LAMMPS/LIGGGHTS text dump");
  c->add_option("DUMP", a->dump, "LAMMPS text dump (id, x, y, z, radius|diameter columns)")->required();
  c->add_option("--kn", a->kn, "normal stiffness k of the LSD law (f = k δ)")->required();
  c->add_option("--walls", a->walls, "wall positions xlo,xhi,ylo,yhi,zlo,zhi")->required();
  c->add_option("--out", a->out, "output directory")->required();
  c->add_option("--seed", a->seed, "seed recorded in the provenance (the run that made the dump)")->check(seed_check());
  c->callback([a] {
    if (!(a->kn > 0)) throw InputError("--kn: stiffness must be > 0");
    const dem::Box box = dem::parse_walls(a->walls, "--walls");
    OutputSet set("--out", a->out);
    set.check_input(a->dump);
    dem::Packing p = dem::read_lammps_dump(a->dump);
    p.box = box;
    p.law.law = "lsd";
    p.law.k = a->kn;
    p.law.gamma = 0;
    p.seed = a->seed;
    for (Eigen::Index i = 0; i < p.size(); ++i)
      for (int ax = 0; ax < 3; ++ax)
        if (p.positions(ax, i) < box.lo[ax] || p.positions(ax, i) > box.hi[ax])
          throw InputError(a->dump + ": particle " + std::to_string(i + 1) + " lies outside the walls given by --walls");
    const auto walls = dem::wall_fields(p, "lammps", {{"dump", a->dump}});
    const dem::DemStats s = dem::analyse_packing(p, 1);
    // All six walls and the summary are swapped in as one set (dem/packing_dir.h), or nothing.
    Json j = dem::write_imported_packing(set, p, walls, s, "import lammps");
    j["inputs"] = {{"dump", a->dump}, {"kn", a->kn}, {"walls", a->walls}, {"seed", a->seed}};
    set.commit(j);
    std::fprintf(stderr, "import: %ld particles, nu = %.5f, wall forces", s.particles, s.volume_fraction);
    for (const auto& w : s.walls) std::fprintf(stderr, " %s=%.10g", w.name.c_str(), w.force);
    std::fprintf(stderr, "\n");
  });
}

}  // namespace granforce::cli
