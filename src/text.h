// Numbers as text: the one formatter for numbers that must read back to the same double.
// Why one place: metadata, dumps, decks and CSVs must all round-trip (%.17g is the shortest
// printf precision that does for every IEEE double); copies of it in each writer had begun to
// differ in buffer size and name.
#pragma once

#include <cstdio>
#include <string>

namespace granforce {

inline std::string round_trip(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace granforce
