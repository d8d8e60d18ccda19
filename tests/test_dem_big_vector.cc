// BigVector (dem/big_vector.h): a std::vector whose large blocks are 2 MiB-aligned and advised
// for transparent huge pages. Checked here: the alignment of large blocks; that small, large,
// copied, swapped, grown and shrunk vectors keep their values (the allocator's two paths, and a
// block that moves from one to the other); and, where the kernel has THP in `always` or
// `madvise` mode, that a touched 64 MiB vector is backed by huge pages at all.
//
// No tolerance: every check is exact. The last one reads /proc/self/smaps_rollup, whose
// AnonHugePages counts every huge page of the process; it asks for at least one, where the
// vector spans 32. It can fail only if the kernel refuses every huge page of the advised block
// (memory too fragmented even for the direct compaction that `madvise` mode does at the fault).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>

#include "dem/big_vector.h"

using namespace granforce::dem;

namespace {

// The kernel's THP mode (the bracketed word of .../enabled), or "" where it cannot be read.
std::string thp_mode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!std::getline(in, line)) return "";
  const auto a = line.find('['), b = line.find(']');
  return a == std::string::npos || b == std::string::npos ? "" : line.substr(a + 1, b - a - 1);
}

// AnonHugePages of this process in kB, or -1 where /proc does not say.
long anon_huge_kb() {
  std::ifstream in("/proc/self/smaps_rollup");
  std::string key;
  long kb = -1;
  while (in >> key) {
    if (key == "AnonHugePages:") {
      in >> kb;
      return kb;
    }
    in.ignore(1 << 12, '\n');
  }
  return -1;
}

}  // namespace

TEST_CASE("BigVector: large blocks are 2 MiB-aligned, small ones come from the default allocator") {
  constexpr std::size_t page = HugePageAllocator<double>::kPage;
  BigVector<double> big(3'000'000, 1.5);  // 24 MB, as one array of 3N doubles at N = 10⁶
  CHECK(reinterpret_cast<std::uintptr_t>(big.data()) % page == 0);
  BigVector<int> big_int(page / sizeof(int), 7);  // exactly kMinBytes: the huge-page path
  CHECK(reinterpret_cast<std::uintptr_t>(big_int.data()) % page == 0);
  BigVector<double> small(100, 2.5);
  CHECK(small.size() == 100);
  CHECK(std::all_of(small.begin(), small.end(), [](double v) { return v == 2.5; }));
}

TEST_CASE("BigVector: values survive copy, swap, growth across the threshold and shrinking") {
  BigVector<long> a(1000);
  std::iota(a.begin(), a.end(), 0L);
  a.resize(1'000'000);  // from the default allocator's block into an aligned one
  for (long i = 0; i < 1000; ++i) REQUIRE(a[i] == i);
  CHECK(a[999'999] == 0);
  BigVector<long> b = a;  // copy of a large block
  CHECK(b == a);
  BigVector<long> c(10, -1);
  c.swap(b);
  CHECK(c == a);
  CHECK(b == BigVector<long>(10, -1));
  c.resize(500);
  c.shrink_to_fit();  // back to the default allocator
  for (long i = 0; i < 500; ++i) REQUIRE(c[i] == i);
}

TEST_CASE("BigVector: a touched 64 MiB vector is backed by huge pages where THP is on") {
  const std::string mode = thp_mode();
  const long before = anon_huge_kb();
  if ((mode != "always" && mode != "madvise") || before < 0) {
    WARN("THP mode '" << mode << "', AnonHugePages " << before << ": nothing to check here");
    return;
  }
  BigVector<double> v(8u << 20, 1.0);  // 64 MiB, touched by the constructor
  const long after = anon_huge_kb();
  INFO("THP mode " << mode << ", AnonHugePages " << before << " -> " << after << " kB");
  CHECK(after - before >= 2048);
  CHECK(v[12345] == 1.0);
}
