// libFuzzer harness for the LAMMPS dump reader (dem/lammps_dump.h): any input must either parse
// into a consistent snapshot or throw InputError; nothing else (crash, other exception, UB, an
// allocation the input cannot justify) is allowed. Build and run: scripts/fuzz_dump.sh (clang++
// -fsanitize=fuzzer,address,undefined). Seeds: tests/data/fuzz_dump_seeds/.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>

#include "dem/lammps_dump.h"
#include "src/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const auto s = granforce::dem::read_dump(in, "fuzz.dump");
    // What parses is whole: every row complete, unique column names, unique ids >= 1.
    if (s.columns.empty() || s.values.size() != static_cast<std::size_t>(s.rows()) * s.columns.size()) std::abort();
    if (std::set<std::string>(s.columns.begin(), s.columns.end()).size() != s.columns.size()) std::abort();
    if (!s.local) {
      const int id = s.column("id");
      if (id < 0 || s.rows() < 1) std::abort();
      std::set<double> ids;
      for (long r = 0; r < s.rows(); ++r)
        if (s.at(r, id) < 1 || !ids.insert(s.at(r, id)).second) std::abort();
    }
  } catch (const granforce::InputError&) {
  }
  return 0;
}
