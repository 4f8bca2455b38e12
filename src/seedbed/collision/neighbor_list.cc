#include "seedbed/collision/neighbor_list.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>

#include "seedbed/core/error.h"

namespace seedbed::collision {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// World box of a geometry: its local bounds rotated (interval arithmetic, exact for the
// axis-aligned orientations used for walls, rollers and probes); infinite where the shape is.
Aabb GeometryBox(const geometry::Geometry& g) {
  Vec3 llo, lhi;
  g.shape.LocalBounds(llo, lhi);
  Aabb box{g.position, g.position};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double r = g.rotation(i, j);
      if (r == 0) continue;
      const double a = r * llo[j], b = r * lhi[j];
      box.lo[i] += std::min(a, b);
      box.hi[i] += std::max(a, b);
    }
  }
  return box;
}

// The runs of one interaction class in a list sorted by PairKey, of n entries whose classes
// class_of(i) gives.
template <class ClassOf>
void MakeRanges(std::size_t n, const ClassOf& class_of, std::vector<ClassRange>& ranges) {
  ranges.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t cls = class_of(i);
    if (ranges.empty() || ranges.back().pair_class != cls) {
      ranges.push_back({cls, static_cast<std::int32_t>(i), static_cast<std::int32_t>(i)});
    }
    ranges.back().end = static_cast<std::int32_t>(i + 1);
  }
}

// Box of clump i's spheres with centres centre_of(s), enlarged by `half` (half the skin).
template <class CentreOf>
Aabb SpheresBox(const particles::ParticleStore& store, int i, double half,
                const CentreOf& centre_of) {
  Aabb box{Vec3::Constant(kInf), Vec3::Constant(-kInf)};
  for (int s = store.first_sphere[i]; s < store.first_sphere[i + 1]; ++s) {
    const Vec3& c = centre_of(s);
    const double r = store.sphere_world[s].radius;
    box.lo = box.lo.cwiseMin(c - Vec3::Constant(r + half));
    box.hi = box.hi.cwiseMax(c + Vec3::Constant(r + half));
  }
  return box;
}

// The same at the spheres' current centres.
Aabb ClumpBox(const particles::ParticleStore& store, int i, double half) {
  return SpheresBox(store, i, half,
                    [&](int s) -> const Vec3& { return store.sphere_world[s].centre; });
}

// Sorts `pairs` and `keys` (built side by side) by key and records the class ranges. Sorted
// through a permutation, so the extra memory is 4 bytes per pair plus one copy of the larger
// array, instead of a keyed copy of both. Without `keep_keys` the keys are freed, unsorted.
template <class Pair>
void SortByKey(std::vector<Pair>& pairs, std::vector<PairKey>& keys,
               std::vector<ClassRange>& ranges, bool keep_keys = true) {
  const std::size_t n = keys.size();
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t x, std::uint32_t y) { return keys[x] < keys[y]; });
  MakeRanges(
      n, [&](std::size_t i) { return keys[order[i]].pair_class(); }, ranges);
  if (keep_keys) {
    std::vector<PairKey> sorted(n);
    for (std::size_t i = 0; i < n; ++i) sorted[i] = keys[order[i]];
    keys.swap(sorted);
  } else {
    std::vector<PairKey>().swap(keys);
  }
  std::vector<Pair> sorted(n);
  for (std::size_t i = 0; i < n; ++i) sorted[i] = pairs[order[i]];
  pairs.swap(sorted);
}

// Replaces `pairs` and `keys` (sorted by key) by the pairs for which keep(k) holds merged with
// `fresh` (sorted, no key of a kept pair among them): the sorted list a full sort would give.
// In place, so the list is never held twice: the kept pairs are moved to the front (keep(k) is
// asked before entry k is overwritten), and the merge fills the result from the back. `keys`
// are the stored keys of `pairs`, or null when key_of(pair) computes them. A `follower` (may be
// null) is told every move (PairFollower).
template <class Pair, class Keep, class KeyOf>
void MergeKept(std::vector<Pair>& pairs, std::vector<PairKey>* keys, const Keep& keep,
               const KeyOf& key_of, const std::vector<Pair>& fresh,
               const std::vector<PairKey>& fresh_keys, PairFollower* follower = nullptr) {
  const std::size_t na = pairs.size(), nb = fresh.size();
  std::size_t kept = 0;
  for (std::size_t k = 0; k < na; ++k) {
    if (!keep(k)) {
      if (follower && follower->Dropped(k)) {
        follower->SetAside(keys ? (*keys)[k] : key_of(pairs[k]));
      }
      continue;
    }
    if (follower && kept != k) follower->Move(k, kept);
    pairs[kept] = pairs[k];
    if (keys) (*keys)[kept] = (*keys)[k];
    ++kept;
  }
  const std::size_t n = kept + nb;
  if (n > pairs.capacity()) {
    // Grown by an eighth beyond what is needed, not doubled.
    pairs.reserve(n + n / 8);
    if (keys) keys->reserve(n + n / 8);
  }
  pairs.resize(n);
  if (keys) keys->resize(n);
  if (follower) follower->Resize(n);
  std::size_t a = kept, b = nb, out = n;
  while (b > 0) {
    --out;
    if (a > 0 && fresh_keys[b - 1] < (keys ? (*keys)[a - 1] : key_of(pairs[a - 1]))) {
      --a;
      if (follower) follower->Move(a, out);
      pairs[out] = pairs[a];
      if (keys) (*keys)[out] = (*keys)[a];
    } else {
      --b;
      if (follower) follower->Fresh(out, fresh_keys[b]);
      pairs[out] = fresh[b];
      if (keys) (*keys)[out] = fresh_keys[b];
    }
  }
  if (follower) follower->Done();
}

}  // namespace

// Pairs in blocks of a fixed size: collecting an unknown number of them never holds them twice
// (a growing vector copies them over), and the blocks are freed as they are read.
class PairBlocks {
 public:
  void push_back(const SpherePair& p) {
    if (blocks_.empty() || fill_ == kBlockPairs) {
      blocks_.push_back(std::make_unique_for_overwrite<SpherePair[]>(kBlockPairs));
      fill_ = 0;
    }
    blocks_.back()[fill_++] = p;
    ++size_;
  }
  std::size_t size() const { return size_; }
  template <class Visit>
  void ForEach(const Visit& visit) {
    Walk(visit, /*free=*/false);
  }
  // ForEach, freeing each block once it has been visited.
  template <class Visit>
  void Drain(const Visit& visit) {
    Walk(visit, /*free=*/true);
    blocks_.clear();
    fill_ = size_ = 0;
  }

 private:
  template <class Visit>
  void Walk(const Visit& visit, bool free) {
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      const std::size_t n = b + 1 < blocks_.size() ? kBlockPairs : fill_;
      for (std::size_t i = 0; i < n; ++i) visit(blocks_[b][i]);
      if (free) blocks_[b].reset();
    }
  }
  static constexpr std::size_t kBlockPairs = 4096;
  std::vector<std::unique_ptr<SpherePair[]>> blocks_;
  std::size_t fill_ = 0;
  std::size_t size_ = 0;
};

namespace {

// Whether the key order of sphere pairs is the order of (class, sphere a, sphere b): the clumps'
// ids increase with their index (as they do unless a caller renumbers them), so a sphere's key
// (its clump's id, its place in the clump) increases with the sphere's index.
bool KeyOrderIsIndexOrder(const particles::ParticleStore& store) {
  for (std::size_t i = 1; i < store.NumClumps(); ++i) {
    if (!(store.id[i - 1] < store.id[i])) return false;
  }
  return store.NumSpheres() < (std::size_t{1} << 31);
}

// At most this many interaction classes among the sphere pairs are sorted by counting.
constexpr std::size_t kMaxCountedClasses = 8;

[[noreturn]] void MissingLaw(const std::vector<std::string>& names, int m1, int m2) {
  Fail("no contact law for materials '", names.at(m1), "' and '", names.at(m2),
       "' (add a contact.pairs entry with materials: [", names.at(m1), ", ", names.at(m2), "])");
}

}  // namespace

PairKey NeighborList::KeyOf(const particles::ParticleStore& store, std::uint32_t pair_class,
                            const SpherePair& p) {
  return {pair_class,
          SphereKey(store.id[store.sphere_clump[p.sphere_a]], store.sphere_local[p.sphere_a]),
          SphereKey(store.id[store.sphere_clump[p.sphere_b]], store.sphere_local[p.sphere_b])};
}

PairKey NeighborList::SphereKeyOf(const particles::ParticleStore& store, std::size_t k) const {
  const auto i = static_cast<std::int32_t>(k);
  std::uint32_t cls = 0;
  for (const ClassRange& r : sphere_ranges_) {
    if (i >= r.begin && i < r.end) {
      cls = r.pair_class;
      break;
    }
  }
  return KeyOf(store, cls, sphere_pairs_[k]);
}

KeyView NeighborList::SphereKeys(const particles::ParticleStore& store) const {
  return {sphere_pairs_.size(), this, &store, [](const void* list, const void* s, std::size_t k) {
            return static_cast<const NeighborList*>(list)->SphereKeyOf(
                *static_cast<const particles::ParticleStore*>(s), k);
          }};
}

NeighborList::ProxyBox NeighborList::Outward(const Aabb& box) {
  ProxyBox out;
  for (int i = 0; i < 3; ++i) {
    float lo = static_cast<float>(box.lo[i]), hi = static_cast<float>(box.hi[i]);
    if (static_cast<double>(lo) > box.lo[i])
      lo = std::nextafter(lo, -std::numeric_limits<float>::infinity());
    if (static_cast<double>(hi) < box.hi[i])
      hi = std::nextafter(hi, std::numeric_limits<float>::infinity());
    out.lo[i] = lo;
    out.hi[i] = hi;
  }
  return out;
}

Aabb NeighborList::ToAabb(const ProxyBox& box) {
  return {Vec3(box.lo[0], box.lo[1], box.lo[2]), Vec3(box.hi[0], box.hi[1], box.hi[2])};
}

bool NeighborList::Contains(const ProxyBox& outer, const Aabb& inner) {
  for (int i = 0; i < 3; ++i) {
    if (!(outer.lo[i] <= inner.lo[i] && inner.hi[i] <= outer.hi[i])) return false;
  }
  return true;
}

Aabb NeighborList::ReferenceBox(const particles::ParticleStore& store, int i) const {
  return SpheresBox(store, i, 0.5 * options_.skin,
                    [&](int s) -> const Vec3& { return sphere_reference_[s]; });
}

void NeighborList::RemoveClumps(std::span<const int> map) {
  std::vector<ProxyBox> kept;
  for (std::size_t i = 0; i < map.size() && i < proxy_boxes_.size(); ++i) {
    if (map[i] >= 0) kept.push_back(proxy_boxes_[i]);
  }
  proxy_boxes_ = std::move(kept);
  sphere_reference_.clear();  // forces a full build
}

void NeighborList::Build(const particles::ParticleStore& store,
                         std::span<const geometry::Geometry> geometries, Broadphase& broadphase,
                         const PairClassTable& classes,
                         const std::vector<std::string>& material_names) {
  const int n_clumps = static_cast<int>(store.NumClumps());
  const PeriodicAxis& per = broadphase.options().periodic;
  period_ = Vec3::Zero();
  if (per.Enabled()) period_[per.axis] = per.Length();

  // Every sphere's current centre becomes its reference; the required boxes (the union of the
  // child spheres, enlarged by half the skin) are those of the reference centres.
  sphere_reference_.resize(store.NumSpheres());
  for (std::size_t s = 0; s < store.NumSpheres(); ++s)
    sphere_reference_[s] = store.sphere_world[s].centre;
  // Proxies move only when the required box leaves them; the ghost margin only grows.
  const std::size_t old = proxy_boxes_.size();
  proxy_boxes_.resize(n_clumps);
  const Vec3 slack = Vec3::Constant(options_.proxy_slack);
  std::vector<int> changed;
  double margin = ghost_margin_, extent = 0;
  for (int i = 0; i < n_clumps; ++i) {
    const Aabb box = ReferenceBox(store, i);
    if (static_cast<std::size_t>(i) >= old || !Contains(proxy_boxes_[i], box)) {
      proxy_boxes_[i] = Outward({box.lo - slack, box.hi + slack});
      changed.push_back(i);
    }
    if (per.Enabled()) {
      const int ax = per.axis;
      margin = std::max(margin, 0.5 * (static_cast<double>(proxy_boxes_[i].hi[ax]) -
                                       static_cast<double>(proxy_boxes_[i].lo[ax])));
      extent = std::max(extent, 0.5 * (box.hi[ax] - box.lo[ax]));
    }
  }
  if (margin > ghost_margin_) {
    ghost_margin_ = margin;
    changed.resize(n_clumps);
    for (int i = 0; i < n_clumps; ++i) changed[i] = i;
  }
  if (per.Enabled()) {
    // Minimum image: no clump may reach two images of another, so the period must exceed twice
    // the largest reach between clump centres (two half-extents, with the skin).
    if (per.Length() <= 4 * extent) {
      Fail("periodic length ", per.Length(), " m along ", "xyz"[per.axis],
           " is too short for these clumps: it must exceed ", 4 * extent,
           " m (twice the largest clump size plus the skin)");
    }
  }
  num_proxy_updates_ += static_cast<std::int64_t>(changed.size());
  // Clump pairs are expanded into sphere pairs within the skin as the broadphase finds them.
  // The old list goes first (the history has set its entries aside).
  std::vector<SpherePair>().swap(sphere_pairs_);
  PairBlocks found;
  num_body_pairs_ = broadphase.FindPairs(
      changed, [&](int i) { return ToAabb(proxy_boxes_[i]); }, ghost_margin_,
      [&](const BodyPair& bp) {
        AddSpherePairs(store, classes, material_names, bp,
                       [&](const SpherePair& p, std::uint32_t) { found.push_back(p); });
      });
  // Sorted without keys when that gives key order (by counting into (class, sphere a) buckets,
  // then by sphere b), else by key.
  if (!KeyOrderIsIndexOrder(store) || !SortByIndex(store, classes, found)) {
    std::vector<PairKey> keys;
    keys.reserve(found.size());
    sphere_pairs_.reserve(found.size());
    found.Drain([&](const SpherePair& p) {
      sphere_pairs_.push_back(p);
      keys.push_back(KeyOf(store, ClassOf(store, classes, p), p));
    });
    SortByKey(sphere_pairs_, keys, sphere_ranges_, /*keep_keys=*/false);
  }
  ++num_builds_;
  geometry_reference_.clear();  // every clump has new boxes: scan every geometry
  UpdateGeometryPairs(store, geometries, classes, material_names, {}, nullptr);
}

std::uint32_t NeighborList::ClassOf(const particles::ParticleStore& store,
                                    const PairClassTable& classes, const SpherePair& p) {
  return static_cast<std::uint32_t>(classes.Of(store.material[store.sphere_clump[p.sphere_a]],
                                               store.material[store.sphere_clump[p.sphere_b]]));
}

bool NeighborList::SortByIndex(const particles::ParticleStore& store, const PairClassTable& classes,
                               PairBlocks& found) {
  // The classes present, numbered in ascending order.
  const std::int32_t max_class =
      classes.cls.empty() ? -1 : *std::max_element(classes.cls.begin(), classes.cls.end());
  std::vector<std::int32_t> counted(static_cast<std::size_t>(max_class + 1), -1);
  found.ForEach([&](const SpherePair& p) { counted[ClassOf(store, classes, p)] = 0; });
  std::size_t nc = 0;
  for (auto& c : counted) {
    if (c == 0) c = static_cast<std::int32_t>(nc++);
  }
  if (nc > kMaxCountedClasses) return false;
  const std::size_t ns = store.NumSpheres();
  auto bucket = [&](const SpherePair& p) {
    return static_cast<std::size_t>(counted[ClassOf(store, classes, p)]) * ns +
           static_cast<std::size_t>(p.sphere_a);
  };
  // end[j] counts bucket j, then becomes where it starts, and after the scatter where it ends.
  std::vector<std::uint32_t> end(nc * ns + 1, 0);
  found.ForEach([&](const SpherePair& p) { ++end[bucket(p) + 1]; });
  for (std::size_t j = 1; j < end.size(); ++j) end[j] += end[j - 1];
  const std::size_t n = found.size();
  sphere_pairs_.reserve(n + n / 8);  // room for the partial builds to come
  sphere_pairs_.resize(n);
  found.Drain([&](const SpherePair& p) { sphere_pairs_[end[bucket(p)]++] = p; });
  // Within a bucket (one sphere a, a few pairs) by sphere b.
  std::size_t lo = 0;
  for (std::size_t j = 0; j + 1 < end.size(); ++j) {
    const std::size_t hi = end[j];
    for (std::size_t i = lo + 1; i < hi; ++i) {
      const SpherePair p = sphere_pairs_[i];
      std::size_t k = i;
      for (; k > lo && p.sphere_b < sphere_pairs_[k - 1].sphere_b; --k) {
        sphere_pairs_[k] = sphere_pairs_[k - 1];
      }
      sphere_pairs_[k] = p;
    }
    lo = hi;
  }
  MakeRanges(
      n, [&](std::size_t k) { return ClassOf(store, classes, sphere_pairs_[k]); }, sphere_ranges_);
  return true;
}

template <class Add>
void NeighborList::AddSpherePairs(const particles::ParticleStore& store,
                                  const PairClassTable& classes,
                                  const std::vector<std::string>& material_names,
                                  const BodyPair& bp, const Add& add) const {
  const double skin = options_.skin;
  int A = bp.a, B = bp.b;
  int image = bp.image_a - bp.image_b;
  if (store.id[A] > store.id[B]) std::swap(A, B), image = -image;
  const Vec3 shift = image * period_;
  if (!ReferenceBox(store, A).Overlaps(ReferenceBox(store, B).Shifted(shift))) return;
  const int cls = classes.Of(store.material[A], store.material[B]);
  if (cls < 0) MissingLaw(material_names, store.material[A], store.material[B]);
  // Distances between the reference centres (the current ones for a clump just re-referenced).
  for (int p = store.first_sphere[A]; p < store.first_sphere[A + 1]; ++p) {
    const Vec3& cp = sphere_reference_[p];
    const double rp = store.sphere_radius[p];
    for (int q = store.first_sphere[B]; q < store.first_sphere[B + 1]; ++q) {
      const double reach = rp + store.sphere_radius[q] + skin;
      if ((sphere_reference_[q] + shift - cp).squaredNorm() >= reach * reach) continue;
      add(SpherePair{p, q, image}, static_cast<std::uint32_t>(cls));
    }
  }
}

bool NeighborList::BuildPartial(const particles::ParticleStore& store,
                                std::span<const geometry::Geometry> geometries,
                                Broadphase& broadphase, const PairClassTable& classes,
                                const std::vector<std::string>& material_names,
                                std::span<const int> moved, PairFollower* follower) {
  const int n_clumps = static_cast<int>(store.NumClumps());
  if (!broadphase.SupportsQueries() || sphere_reference_.size() != store.NumSpheres() ||
      proxy_boxes_.size() != static_cast<std::size_t>(n_clumps)) {
    return false;
  }
  const double half = 0.5 * options_.skin;
  const Vec3 slack = Vec3::Constant(options_.proxy_slack);
  const PeriodicAxis& per = broadphase.options().periodic;
  // The moved clumps' new boxes, checked before anything changes: a clump that turned wider
  // along the periodic axis than the ghosts allow for (or than the period allows) needs the
  // full build.
  std::vector<Aabb> boxes(moved.size());
  for (std::size_t k = 0; k < moved.size(); ++k) {
    boxes[k] = ClumpBox(store, moved[k], half);
    if (per.Enabled()) {
      const double extent = 0.5 * (boxes[k].hi[per.axis] - boxes[k].lo[per.axis]);
      if (4 * extent >= per.Length() || extent + options_.proxy_slack > ghost_margin_) {
        return false;
      }
    }
  }
  std::vector<char> is_moved(n_clumps, 0);
  std::vector<int> changed;
  for (std::size_t k = 0; k < moved.size(); ++k) {
    const int i = moved[k];
    is_moved[i] = 1;
    if (!Contains(proxy_boxes_[i], boxes[k])) {
      proxy_boxes_[i] = Outward({boxes[k].lo - slack, boxes[k].hi + slack});
      changed.push_back(i);
    }
    for (int s = store.first_sphere[i]; s < store.first_sphere[i + 1]; ++s) {
      sphere_reference_[s] = store.sphere_world[s].centre;
    }
  }
  num_proxy_updates_ += static_cast<std::int64_t>(changed.size());
  // The moved clumps' pairs, found afresh and sorted; the others' pairs are kept as they are.
  // Each thread expands the clump pairs it finds into its own lists, which are then joined (the
  // sort makes the order of the join irrelevant); an error (a missing contact law) is raised
  // after the threads.
  struct Found {
    std::vector<SpherePair> pairs;
    std::vector<PairKey> keys;
    std::exception_ptr error;
  };
  std::vector<Found> found(static_cast<std::size_t>(std::max(1, omp_get_max_threads())));
  broadphase.FindPairsOf(
      changed, [&](int i) { return ToAabb(proxy_boxes_[i]); }, moved, is_moved, ghost_margin_,
      [&](int t, const BodyPair& bp) {
        Found& f = found[static_cast<std::size_t>(t)];
        if (f.error) return;
        try {
          AddSpherePairs(store, classes, material_names, bp,
                         [&](const SpherePair& p, std::uint32_t cls) {
                           f.pairs.push_back(p);
                           f.keys.push_back(KeyOf(store, cls, p));
                         });
        } catch (...) {
          f.error = std::current_exception();
        }
      });
  for (const Found& f : found) {
    if (f.error) std::rethrow_exception(f.error);
  }
  std::vector<SpherePair> fresh = std::move(found[0].pairs);
  std::vector<PairKey> fresh_keys = std::move(found[0].keys);
  for (std::size_t t = 1; t < found.size(); ++t) {
    fresh.insert(fresh.end(), found[t].pairs.begin(), found[t].pairs.end());
    fresh_keys.insert(fresh_keys.end(), found[t].keys.begin(), found[t].keys.end());
    std::vector<SpherePair>().swap(found[t].pairs);
    std::vector<PairKey>().swap(found[t].keys);
  }
  std::vector<ClassRange> unused;
  SortByKey(fresh, fresh_keys, unused);
  auto class_of = [&](const SpherePair& p) { return ClassOf(store, classes, p); };
  MergeKept(
      sphere_pairs_, nullptr,
      [&](std::size_t k) {
        return !is_moved[store.sphere_clump[sphere_pairs_[k].sphere_a]] &&
               !is_moved[store.sphere_clump[sphere_pairs_[k].sphere_b]];
      },
      [&](const SpherePair& p) { return KeyOf(store, class_of(p), p); }, fresh, fresh_keys,
      follower);
  MakeRanges(
      sphere_pairs_.size(), [&](std::size_t k) { return class_of(sphere_pairs_[k]); },
      sphere_ranges_);
  ++num_builds_;
  ++num_partial_builds_;
  UpdateGeometryPairs(store, geometries, classes, material_names, moved, is_moved.data());
  return true;
}

void NeighborList::BuildGeometry(const particles::ParticleStore& store,
                                 std::span<const geometry::Geometry> geometries,
                                 const PairClassTable& classes,
                                 const std::vector<std::string>& material_names) {
  UpdateGeometryPairs(store, geometries, classes, material_names, {}, nullptr);
}

void NeighborList::UpdateGeometryPairs(const particles::ParticleStore& store,
                                       std::span<const geometry::Geometry> geometries,
                                       const PairClassTable& classes,
                                       const std::vector<std::string>& material_names,
                                       std::span<const int> moved, const char* is_moved) {
  const double skin = options_.skin;
  const int n_clumps = static_cast<int>(store.NumClumps());
  const int axis = period_.x() > 0 ? 0 : period_.y() > 0 ? 1 : period_.z() > 0 ? 2 : -1;
  // A geometry still at its reference position keeps the pairs of the clumps that kept theirs:
  // the same pairs a scan would find, since neither its box nor theirs has changed. Only the
  // geometries that moved, and the moved clumps against the others, are scanned.
  const bool incremental =
      geometry_reference_.size() == geometries.size() && (is_moved != nullptr || moved.empty());
  std::vector<char> redo(geometries.size(), 1);
  if (incremental) {
    for (std::size_t g = 0; g < geometries.size(); ++g) {
      redo[g] = geometries[g].position != geometry_reference_[g] ? 1 : 0;
    }
  }
  std::vector<GeometryPair> fresh;
  std::vector<PairKey> fresh_keys;
  for (std::size_t g = 0; g < geometries.size(); ++g) {
    if (!redo[g] && moved.empty()) continue;
    const geometry::Geometry& geo = geometries[g];
    Aabb gbox = GeometryBox(geo);
    gbox.lo -= Vec3::Constant(0.5 * skin);
    gbox.hi += Vec3::Constant(0.5 * skin);
    // A geometry that spans the periodic axis meets every clump in its own image.
    const bool spans = axis < 0 || (std::isinf(gbox.lo[axis]) && std::isinf(gbox.hi[axis]));
    const double gcentre = spans ? 0 : 0.5 * (gbox.lo[axis] + gbox.hi[axis]);
    auto scan = [&](int c) {
      const Aabb cbox = ReferenceBox(store, c);
      int image = 0;
      if (!spans) {
        const double ccentre = 0.5 * (cbox.lo[axis] + cbox.hi[axis]);
        image = static_cast<int>(std::lround((gcentre - ccentre) / period_[axis]));
      }
      const Vec3 shift = image * period_;
      if (!gbox.Overlaps(cbox.Shifted(shift))) return;
      const int cls = classes.Of(store.material[c], geo.material);
      if (cls < 0) MissingLaw(material_names, store.material[c], geo.material);
      for (int p = store.first_sphere[c]; p < store.first_sphere[c + 1]; ++p) {
        if (geo.DistanceWorld(sphere_reference_[p] + shift).distance - store.sphere_radius[p] >=
            skin) {
          continue;
        }
        fresh_keys.push_back({static_cast<std::uint32_t>(cls),
                              SphereKey(store.id[c], store.sphere_local[p]),
                              GeometryKey(static_cast<std::uint32_t>(g))});
        fresh.push_back({p, c, static_cast<std::int32_t>(g), image});
      }
    };
    if (redo[g]) {
      for (int c = 0; c < n_clumps; ++c) scan(c);
    } else {
      for (int c : moved) scan(c);
    }
  }
  std::vector<ClassRange> unused;
  SortByKey(fresh, fresh_keys, unused);
  if (incremental) {
    MergeKept(
        geometry_pairs_, &geometry_keys_,
        [&](std::size_t k) {
          const GeometryPair& p = geometry_pairs_[k];
          return !redo[p.geometry] && (is_moved == nullptr || !is_moved[p.clump]);
        },
        [](const GeometryPair&) { return PairKey(); }, fresh, fresh_keys);
  } else {
    geometry_pairs_.swap(fresh);
    geometry_keys_.swap(fresh_keys);
  }
  MakeRanges(
      geometry_keys_.size(), [&](std::size_t k) { return geometry_keys_[k].pair_class(); },
      geometry_ranges_);
  geometry_reference_.resize(geometries.size());
  for (std::size_t g = 0; g < geometries.size(); ++g)
    geometry_reference_[g] = geometries[g].position;
  ++num_geometry_builds_;
}

NeighborList::Rebuild NeighborList::NeedsRebuild(
    const particles::ParticleStore& store, std::span<const geometry::Geometry> geometries) const {
  if (sphere_reference_.size() != store.NumSpheres() ||
      geometry_reference_.size() != geometries.size()) {
    return Rebuild::kFull;
  }
  const double limit2 = 0.25 * options_.skin * options_.skin;
  const int n = static_cast<int>(store.NumSpheres());
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(| : moved) if (n > 4000)
  for (int s = 0; s < n; ++s) {
    moved |= (store.sphere_world[s].centre - sphere_reference_[s]).squaredNorm() > limit2;
  }
  if (moved) return Rebuild::kFull;
  return GeometryMoved(geometries) ? Rebuild::kGeometry : Rebuild::kNone;
}

bool NeighborList::GeometryMoved(std::span<const geometry::Geometry> geometries) const {
  if (geometry_reference_.size() != geometries.size()) return true;
  const double limit2 = 0.25 * options_.skin * options_.skin;
  for (std::size_t g = 0; g < geometries.size(); ++g) {
    if ((geometries[g].position - geometry_reference_[g]).squaredNorm() > limit2) return true;
  }
  return false;
}

}  // namespace seedbed::collision
