#include "seedbed/core/lazy_array.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>

#include "seedbed/core/types.h"

namespace seedbed {
namespace {

// Resident set of this process [bytes], from /proc/self/statm.
std::int64_t Resident() {
  std::ifstream statm("/proc/self/statm");
  std::int64_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * sysconf(_SC_PAGESIZE);
}

// Room for 2^27 results (3 GiB of address space) costs nothing until it is written; writing the
// first 10 000 makes about their 240 kB resident, not more.
TEST(LazyArray, OnlyWrittenPagesBecomeResident) {
  const std::int64_t before = Resident();
  LazyArray<Vec3> a;
  a.Reserve(std::size_t{1} << 27);
  EXPECT_EQ(a.capacity(), std::size_t{1} << 27);
  EXPECT_LT(Resident() - before, 1 << 20);
  for (int i = 0; i < 10000; ++i) a[i] = Vec3(i, 2.0 * i, 3.0 * i);
  const std::int64_t grown = Resident() - before;
  EXPECT_GE(grown, 10000 * static_cast<std::int64_t>(sizeof(Vec3)) - 8192);
  EXPECT_LT(grown, 2 << 20);
  EXPECT_EQ(a[9999], Vec3(9999, 19998, 29997));
}

TEST(LazyArray, ReserveKeepsASmallerSizeAndMovesOwnership) {
  LazyArray<double> a;
  EXPECT_EQ(a.capacity(), 0u);
  a.Reserve(0);
  EXPECT_EQ(a.data(), nullptr);
  a.Reserve(1000);
  a[999] = 4.5;
  const double* data = a.data();
  a.Reserve(10);  // fits: the mapping and its contents stay
  EXPECT_EQ(a.data(), data);
  EXPECT_EQ(a[999], 4.5);
  LazyArray<double> b = std::move(a);
  EXPECT_EQ(b.data(), data);
  EXPECT_EQ(b[999], 4.5);
  EXPECT_EQ(a.capacity(), 0u);  // NOLINT(bugprone-use-after-move): moved-from is empty
  b.Reserve(2000);              // grows: fresh room
  EXPECT_EQ(b.capacity(), 2000u);
}

}  // namespace
}  // namespace seedbed
