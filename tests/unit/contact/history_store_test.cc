#include "seedbed/contact/history_store.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <vector>

#include "seedbed/core/error.h"

namespace seedbed::contact {
namespace {

using collision::PairKey;

PairKey Key(std::uint64_t a, std::uint64_t b) { return {0, a, b}; }

// Keys 0, step, 2 step, ... below n * step: pair (i, i + 1) for the i listed.
std::vector<PairKey> Keys(std::uint64_t n, std::uint64_t step, std::uint64_t offset = 0) {
  std::vector<PairKey> keys;
  for (std::uint64_t i = 0; i < n; ++i)
    keys.push_back(Key(offset + i * step, offset + i * step + 1));
  return keys;
}

// An entry's slots carry its key, so where each one went can be read back.
void Fill(HistoryStore& h, const std::vector<PairKey>& keys, int every) {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (i % every != 0) continue;
    double* slots = h.Activate(i);
    for (int s = 0; s < h.stride(); ++s) slots[s] = static_cast<double>(keys[i].a()) + 0.25 * s;
  }
}

TEST(HistoryStore, RemapCarriesActiveEntriesByKeyAndStartsNewOnesAtZero) {
  HistoryStore h(3);
  const auto first = Keys(10, 2);  // a = 0, 2, ..., 18
  h.Remap(first);
  Fill(h, first, 1);
  h.Reset(4);  // a = 8 ends: inactive
  EXPECT_EQ(h.NumActive(), 9u);
  EXPECT_THROW(h.Remap(first), InternalError) << "a store that mirrors a list is detached first";
  EXPECT_THROW(h.Detach(std::span<const PairKey>(first.data(), first.size() - 1)), InternalError)
      << "keys of another size";
  h.Detach(first);
  EXPECT_EQ(h.size(), 0u);
  EXPECT_EQ(h.ActiveEntries(std::span<const PairKey>()).keys.size(), 9u)
      << "set aside: the active entries only";
  // The new list drops a = 0 and 2, keeps the rest and adds the odd ones in between.
  std::vector<PairKey> next;
  for (std::uint64_t a = 3; a < 22; ++a) next.push_back(Key(a, a + 1));
  h.Remap(next);
  ASSERT_EQ(h.size(), next.size());
  for (std::size_t i = 0; i < next.size(); ++i) {
    const std::uint64_t a = next[i].a();
    const bool carried = a % 2 == 0 && a <= 18 && a != 8;
    EXPECT_EQ(h.Active(i), carried) << "a = " << a;
    if (!carried) continue;
    for (int s = 0; s < 3; ++s) EXPECT_EQ(h.Slots(i)[s], static_cast<double>(a) + 0.25 * s);
  }
  EXPECT_EQ(h.NumActive(), 7u);  // 4, 6, 10, 12, 14, 16, 18
  // A contact that starts begins at zero, also in the place of one that ended.
  h.Reset(1);  // a = 4
  for (std::size_t i : {std::size_t{0}, std::size_t{1}}) {
    const double* slots = h.Activate(i);
    for (int s = 0; s < 3; ++s) EXPECT_EQ(slots[s], 0.0) << "entry " << i;
  }
  EXPECT_EQ(h.NumActive(), 8u);
}

// The merge is cut into chunks of 8192 new keys that the threads share; the result must not
// depend on the cut or on the number of threads, including chunks that start before, inside and
// after the old list.
TEST(HistoryStore, RemapOfManyKeysIsTheSameOnOneAndTwoThreads) {
  const auto old_keys = Keys(30000, 3, 5000);  // a = 5000, 5003, ...
  const auto new_keys = Keys(50000, 2);        // a = 0, 2, ... 99998
  std::vector<std::vector<double>> slots;
  std::vector<std::vector<bool>> active;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    HistoryStore h(2);
    h.Remap(old_keys);
    Fill(h, old_keys, 2);
    h.Detach(old_keys);
    h.Remap(new_keys);
    std::vector<double> s;
    std::vector<bool> a;
    for (std::size_t i = 0; i < h.size(); ++i) {
      a.push_back(h.Active(i));
      if (h.Active(i)) s.insert(s.end(), h.Slots(i), h.Slots(i) + 2);
    }
    slots.push_back(s);
    active.push_back(a);
    // Carried: a in both lists (a = 5000 + 3 i even: i even) and active (i even).
    EXPECT_EQ(h.NumActive(), 15000u);
    for (std::size_t i = 0; i < h.size(); ++i) {
      if (!h.Active(i)) continue;
      EXPECT_EQ(h.Slots(i)[1], static_cast<double>(new_keys[i].a()) + 0.25);
    }
  }
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(slots[0], slots[1]);
  EXPECT_EQ(active[0], active[1]);
}

// Contacts starting and ending over many passes without a rebuild: every active entry keeps
// what was last written to it, a restarted one begins at zero, and the places of ended
// contacts are given up before they outnumber the active ones by much.
TEST(HistoryStore, ContactsThatComeAndGoKeepTheirValuesAndBoundedPlaces) {
  const auto keys = Keys(20000, 1);
  HistoryStore h(2);
  h.Remap(keys);
  std::vector<double> expect(keys.size(), -1);  // -1: inactive
  std::size_t most = 0;
  for (int pass = 0; pass < 60; ++pass) {
    h.Prepare();
#pragma omp parallel for schedule(dynamic, 256)
    for (int i = 0; i < static_cast<int>(keys.size()); ++i) {
      const int phase = (i * 7 + pass) % 5;
      if (phase < 2) {
        h.Reset(i);
        expect[i] = -1;
        continue;
      }
      double* slots = h.Activate(i);
      if (expect[i] < 0) {
        EXPECT_EQ(slots[0], 0.0);
        EXPECT_EQ(slots[1], 0.0);
      } else {
        EXPECT_EQ(slots[0], expect[i]);
        EXPECT_EQ(slots[1], -expect[i]);
      }
      expect[i] = slots[0] = pass * 100000.0 + i;
      slots[1] = -slots[0];
    }
    most = std::max(most, h.PlacesUsed());
  }
  std::size_t active = 0;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    ASSERT_EQ(h.Active(i), expect[i] >= 0) << "entry " << i;
    if (expect[i] < 0) continue;
    ++active;
    EXPECT_EQ(h.Slots(i)[0], expect[i]);
  }
  EXPECT_EQ(h.NumActive(), active);
  // Three fifths active; a pass can start every entry, so the buffer may hold up to twice the
  // active ones plus the spare before it is remade.
  EXPECT_LE(most, 2 * active + keys.size() + 4096);
  const auto entries = h.ActiveEntries(keys);
  EXPECT_EQ(entries.keys.size(), active);
}

TEST(HistoryStore, RestoredEntriesArePlacedByTheNextRemap) {
  HistoryStore h(2);
  HistoryStore::Entries e;
  e.keys = {Key(4, 5), Key(9, 10), Key(30, 31)};  // the last is not in the new list
  e.values = {1, 2, 3, 4, 5, 6};
  h.Restore(e);
  const auto keys = Keys(12, 1);  // a = 0 .. 11
  h.Remap(keys);
  EXPECT_EQ(h.NumActive(), 2u);
  EXPECT_TRUE(h.Active(4));
  EXPECT_TRUE(h.Active(9));
  EXPECT_EQ(h.Slots(4)[0], 1);
  EXPECT_EQ(h.Slots(9)[1], 4);
  const auto back = h.ActiveEntries(keys);
  EXPECT_EQ(back.keys, (std::vector<PairKey>{Key(4, 5), Key(9, 10)}));
  EXPECT_EQ(back.values, (std::vector<double>{1, 2, 3, 4}));
}

// Entries restored while the store mirrors a list (a tile of soil added under a running roller)
// leave it mirroring that list until the next rebuild, which places them with the active
// entries; a restored entry wins over an active one of the same key.
TEST(HistoryStore, EntriesRestoredWhileMirroringAListJoinTheActiveOnesAtTheNextRebuild) {
  HistoryStore h(2);
  const auto keys = Keys(6, 1);  // a = 0 .. 5
  h.Remap(keys);
  Fill(h, keys, 2);  // a = 0, 2, 4 active with slots (a, a + 0.25)
  HistoryStore::Entries e;
  e.keys = {Key(2, 3), Key(5, 6), Key(7, 8)};
  e.values = {-1, -2, -3, -4, -5, -6};
  h.Restore(e);
  ASSERT_EQ(h.size(), keys.size()) << "still mirrors its list";
  EXPECT_EQ(h.Slots(4)[0], 4);
  h.Detach(keys);
  const auto next = Keys(9, 1);  // a = 0 .. 8
  h.Remap(next);
  EXPECT_EQ(h.NumActive(), 5u);  // 0 and 4 carried; 2 (restored over), 5 and 7 restored
  EXPECT_EQ(h.Slots(0)[1], 0.25);
  EXPECT_EQ(h.Slots(2)[0], -1);
  EXPECT_EQ(h.Slots(4)[1], 4.25);
  EXPECT_EQ(h.Slots(5)[1], -4);
  EXPECT_EQ(h.Slots(7)[0], -5);
  EXPECT_FALSE(h.Active(3));
}

TEST(HistoryStore, RestoreRejectsMismatchedOrUnsortedEntries) {
  HistoryStore h(2);
  HistoryStore::Entries e;
  e.keys = {Key(1, 2)};
  e.values = {1};
  EXPECT_THROW(h.Restore(e), std::exception);
  e.keys = {Key(3, 4), Key(1, 2)};
  e.values = {1, 2, 3, 4};
  EXPECT_THROW(h.Restore(e), std::exception);
}

}  // namespace
}  // namespace seedbed::contact
