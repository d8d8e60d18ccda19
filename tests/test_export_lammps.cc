// `granforce export lammps` pieces: scene.json round trip, the deck's law/walls/protocol lines,
// and laws without an exact LAMMPS counterpart refused with the reason. The deck itself runs in
// tests/engines/lammps_export_roundtrip.sh (Debian's lammps, 2 ranks).
#include <catch2/catch.hpp>
#include <filesystem>

#include "dem/lammps_deck.h"
#include "dem/scene.h"
#include "src/errors.h"

using namespace granforce;
using namespace granforce::dem;
using Catch::Matchers::Contains;

namespace {
DemOptions small() {
  DemOptions o;
  o.particles = 200;
  o.seed = 2;
  o.epsilon = 1e-6;
  o.growth_steps = 3000;
  return o;
}
}  // namespace

TEST_CASE("scene.json round trip", "[export]") {
  const Scene s = scene_from_options(small());
  const auto path = (std::filesystem::temp_directory_path() / "granforce-test-scene.json").string();
  write_scene_json(path, s);
  const Scene r = read_scene_json(path);
  CHECK(r.options.particles == 200);
  CHECK(r.options.seed == 2);
  CHECK(r.law.k == s.law.k);
  CHECK(r.law.gamma == s.law.gamma);  // 17 digits written, the same double read
  CHECK(r.dt == s.dt);
  for (int a = 0; a < 3; ++a) {
    CHECK(r.walls.lo[a] == s.walls.lo[a]);
    CHECK(r.walls.hi[a] == s.walls.hi[a]);
  }
  CHECK(r.wall_columns[5] == "f_wz1");
  CHECK_THAT([&] {
    try {
      (void)read_scene_json(path + ".missing");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  }(), Contains("cannot open"));
}

TEST_CASE("the deck: same law, walls and protocol; refusals name the reason", "[export]") {
  const Scene s = scene_from_options(small());
  const std::string d = lammps_deck(s);
  CHECK_THAT(d, Contains("pair_coeff * * hooke 100000 ") && Contains("damping velocity"));
  CHECK_THAT(d, Contains("fix wx0 all wall/gran granular hooke") && Contains("xplane 0 NULL contacts"));
  CHECK_THAT(d, Contains("fix grow all adapt 1 atom diameter v_s scale yes reset no mass no"));
  CHECK_THAT(d, Contains("run 3000\n") && Contains("fix halt all halt 100 v_ratio <= 9.9999999999999995e-07"));
  CHECK_THAT(d, Contains("dump final all custom 1 final.dump id type radius x y z f_wx0[1] f_wx0[2]"));
  DemOptions p = small();
  p.protocol = "pressure";
  const std::string dp = lammps_deck(scene_from_options(p));
  CHECK_THAT(dp, Contains("fix wx1 all wall/gran/region granular hooke") && Contains("region rx1 plane"));
  DemOptions h = small();
  h.law.law = "hertz";
  CHECK_THROWS_WITH(lammps_deck(scene_from_options(h)), Contains("--law") && Contains("sqrt(R*)"));
  h.law.law = "hysteretic";
  CHECK_THROWS_WITH(lammps_deck(scene_from_options(h)), Contains("hysteretic"));
}
