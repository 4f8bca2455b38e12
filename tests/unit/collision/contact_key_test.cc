#include "seedbed/collision/contact_key.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>
#include <vector>

namespace seedbed::collision {
namespace {

// The packed key gives back its parts and sorts exactly as the triple (pair_class, a, b) does,
// up to the largest class and clump id it holds.
TEST(PairKey, PartsRoundTripAndOrderIsThatOfTheTriple) {
  const std::uint64_t max_id = (std::uint64_t{1} << 40) - 1;
  const std::vector<std::uint32_t> classes = {0, 1, 7, 65535};
  const std::vector<std::uint64_t> sides = {SphereKey(0, 0),      SphereKey(0, 255),
                                            SphereKey(1, 0),      SphereKey(123456789, 3),
                                            SphereKey(max_id, 0), SphereKey(max_id, 255)};
  std::vector<PairKey> keys;
  std::vector<std::tuple<std::uint32_t, std::uint64_t, std::uint64_t>> triples;
  for (std::uint32_t c : classes) {
    for (std::uint64_t a : sides) {
      for (std::uint64_t b : {sides[1], sides[4], GeometryKey(0), GeometryKey(9)}) {
        const PairKey k(c, a, b);
        EXPECT_EQ(k.pair_class(), c);
        EXPECT_EQ(k.a(), a);
        EXPECT_EQ(k.b(), b);
        keys.push_back(k);
        triples.emplace_back(c, a, b);
      }
    }
  }
  std::vector<std::size_t> by_key(keys.size()), by_triple(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) by_key[i] = by_triple[i] = i;
  std::reverse(by_key.begin(), by_key.end());
  std::reverse(by_triple.begin(), by_triple.end());
  std::sort(by_key.begin(), by_key.end(), [&](auto x, auto y) { return keys[x] < keys[y]; });
  std::sort(by_triple.begin(), by_triple.end(),
            [&](auto x, auto y) { return triples[x] < triples[y]; });
  EXPECT_EQ(by_key, by_triple);
  EXPECT_EQ(sizeof(PairKey), 16u);
}

}  // namespace
}  // namespace seedbed::collision
