#include "seedbed/collision/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "seedbed/core/error.h"

namespace seedbed::collision {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// World box of a geometry: its local bounds rotated (interval arithmetic, exact for the
// axis-aligned orientations used for walls, rollers and probes) and clipped to `clip`.
Aabb GeometryBox(const geometry::Geometry& g, const Aabb& clip) {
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
  for (int i = 0; i < 3; ++i) {
    box.lo[i] = std::max(box.lo[i], clip.lo[i]);
    box.hi[i] = std::min(box.hi[i], clip.hi[i]);
    if (box.lo[i] > box.hi[i]) box.lo[i] = box.hi[i] = clip.lo[i] - 1;  // outside: no pairs
  }
  return box;
}

template <class Pair>
struct Keyed {
  PairKey key;
  Pair pair;
};

template <class Pair>
void SortByKey(std::vector<Keyed<Pair>>& items, std::vector<Pair>& pairs,
               std::vector<PairKey>& keys, std::vector<ClassRange>& ranges) {
  std::sort(items.begin(), items.end(), [](const auto& x, const auto& y) { return x.key < y.key; });
  pairs.resize(items.size());
  keys.resize(items.size());
  ranges.clear();
  for (std::size_t i = 0; i < items.size(); ++i) {
    pairs[i] = items[i].pair;
    keys[i] = items[i].key;
    const auto cls = items[i].key.pair_class;
    if (ranges.empty() || ranges.back().pair_class != cls) {
      ranges.push_back({cls, static_cast<std::int32_t>(i), static_cast<std::int32_t>(i)});
    }
    ranges.back().end = static_cast<std::int32_t>(i + 1);
  }
}

}  // namespace

void NeighborList::Build(const particles::ParticleStore& store,
                         std::span<const geometry::Geometry> geometries, Broadphase& broadphase,
                         const PairClassTable& classes,
                         const std::vector<std::string>& material_names) {
  const double skin = options_.skin;
  const double half = 0.5 * skin;
  const int n_clumps = static_cast<int>(store.NumClumps());
  const PeriodicAxis& per = broadphase.options().periodic;
  period_ = Vec3::Zero();
  if (per.Enabled()) period_[per.axis] = per.Length();

  // Boxes: union of the child spheres, enlarged by half the skin.
  clump_boxes_.resize(n_clumps);
#pragma omp parallel for schedule(static) if (n_clumps > 2000)
  for (int i = 0; i < n_clumps; ++i) {
    Aabb box{Vec3::Constant(kInf), Vec3::Constant(-kInf)};
    for (int s = store.first_sphere[i]; s < store.first_sphere[i + 1]; ++s) {
      const auto& sw = store.sphere_world[s];
      box.lo = box.lo.cwiseMin(sw.centre - Vec3::Constant(sw.radius + half));
      box.hi = box.hi.cwiseMax(sw.centre + Vec3::Constant(sw.radius + half));
    }
    clump_boxes_[i] = box;
  }
  double ghost_margin = 0;
  if (per.Enabled()) {
    for (const auto& b : clump_boxes_) {
      ghost_margin = std::max(ghost_margin, 0.5 * (b.hi[per.axis] - b.lo[per.axis]));
    }
  }
  const Aabb& world = broadphase.options().world;
  const Vec3 pad = (world.hi - world.lo) * 0.25 + Vec3::Constant(ghost_margin + skin + 0.01);
  const Aabb clip{world.lo - pad, world.hi + pad};
  geometry_boxes_.resize(geometries.size());
  for (std::size_t g = 0; g < geometries.size(); ++g) {
    Aabb box = GeometryBox(geometries[g], clip);
    box.lo -= Vec3::Constant(half);
    box.hi += Vec3::Constant(half);
    geometry_boxes_[g] = box;
    if (per.Enabled() &&
        !(box.lo[per.axis] <= per.lo - ghost_margin && box.hi[per.axis] >= per.hi + ghost_margin)) {
      ghost_margin = std::max(ghost_margin, 0.5 * (box.hi[per.axis] - box.lo[per.axis]));
    }
  }
  if (per.Enabled() && per.Length() <= 4 * ghost_margin) {
    Fail("periodic length ", per.Length(), " m along axis ", per.axis,
         " is too short: it must exceed four times the largest body half-extent plus skin (",
         4 * ghost_margin, " m)");
  }
  broadphase.FindPairs(clump_boxes_, geometry_boxes_, ghost_margin, body_pairs_);

  // Expand body pairs into sphere pairs within the skin.
  std::vector<Keyed<SpherePair>> spheres;
  std::vector<Keyed<GeometryPair>> geoms;
  spheres.reserve(body_pairs_.size() + body_pairs_.size() / 4);
  auto missing_law = [&](int m1, int m2) {
    Fail("no contact law for materials '", material_names.at(m1), "' and '", material_names.at(m2),
         "' (add a contact.pairs entry with materials: [", material_names.at(m1), ", ",
         material_names.at(m2), "])");
  };
  for (const BodyPair& bp : body_pairs_) {
    if (bp.b < n_clumps) {
      int A = bp.a, B = bp.b;
      int image = bp.image_a - bp.image_b;
      if (store.id[A] > store.id[B]) std::swap(A, B), image = -image;
      const int cls = classes.Of(store.material[A], store.material[B]);
      if (cls < 0) missing_law(store.material[A], store.material[B]);
      const Vec3 shift = image * period_;
      for (int p = store.first_sphere[A]; p < store.first_sphere[A + 1]; ++p) {
        const auto& sp = store.sphere_world[p];
        for (int q = store.first_sphere[B]; q < store.first_sphere[B + 1]; ++q) {
          const auto& sq = store.sphere_world[q];
          const double reach = sp.radius + sq.radius + skin;
          if ((sq.centre + shift - sp.centre).squaredNorm() >= reach * reach) continue;
          PairKey key{static_cast<std::uint32_t>(cls),
                      SphereKey(store.id[A], store.sphere_local[p]),
                      SphereKey(store.id[B], store.sphere_local[q])};
          spheres.push_back({key, {p, q, A, B, image}});
        }
      }
    } else {
      const int C = bp.a, G = bp.b - n_clumps;
      const geometry::Geometry& geo = geometries[G];
      const int image = bp.image_b - bp.image_a;
      const int cls = classes.Of(store.material[C], geo.material);
      if (cls < 0) missing_law(store.material[C], geo.material);
      const Vec3 shift = image * period_;
      for (int p = store.first_sphere[C]; p < store.first_sphere[C + 1]; ++p) {
        const auto& sp = store.sphere_world[p];
        if (geo.DistanceWorld(sp.centre + shift).distance - sp.radius >= skin) continue;
        PairKey key{static_cast<std::uint32_t>(cls), SphereKey(store.id[C], store.sphere_local[p]),
                    GeometryKey(static_cast<std::uint32_t>(G))};
        geoms.push_back({key, {p, C, G, image}});
      }
    }
  }
  SortByKey(spheres, sphere_pairs_, sphere_keys_, sphere_ranges_);
  SortByKey(geoms, geometry_pairs_, geometry_keys_, geometry_ranges_);

  // Incidence, in pair order.
  incidence_.offsets.assign(n_clumps + 1, 0);
  for (const auto& p : sphere_pairs_)
    ++incidence_.offsets[p.clump_a + 1], ++incidence_.offsets[p.clump_b + 1];
  for (const auto& p : geometry_pairs_) ++incidence_.offsets[p.clump + 1];
  for (int i = 0; i < n_clumps; ++i) incidence_.offsets[i + 1] += incidence_.offsets[i];
  incidence_.entries.resize(incidence_.offsets[n_clumps]);
  std::vector<std::int32_t> fill(incidence_.offsets.begin(), incidence_.offsets.end() - 1);
  for (std::size_t k = 0; k < sphere_pairs_.size(); ++k) {
    const auto& p = sphere_pairs_[k];
    incidence_.entries[fill[p.clump_a]++] = static_cast<std::uint32_t>(4 * k + 0);
    incidence_.entries[fill[p.clump_b]++] = static_cast<std::uint32_t>(4 * k + 1);
  }
  for (std::size_t k = 0; k < geometry_pairs_.size(); ++k) {
    incidence_.entries[fill[geometry_pairs_[k].clump]++] = static_cast<std::uint32_t>(4 * k + 2);
  }

  sphere_reference_.resize(store.NumSpheres());
  for (std::size_t s = 0; s < store.NumSpheres(); ++s)
    sphere_reference_[s] = store.sphere_world[s].centre;
  geometry_reference_.resize(geometries.size());
  for (std::size_t g = 0; g < geometries.size(); ++g)
    geometry_reference_[g] = geometries[g].position;
  ++num_builds_;
}

bool NeighborList::NeedsRebuild(const particles::ParticleStore& store,
                                std::span<const geometry::Geometry> geometries) const {
  if (sphere_reference_.size() != store.NumSpheres() ||
      geometry_reference_.size() != geometries.size()) {
    return true;
  }
  const double limit2 = 0.25 * options_.skin * options_.skin;
  for (std::size_t g = 0; g < geometries.size(); ++g) {
    if ((geometries[g].position - geometry_reference_[g]).squaredNorm() > limit2) return true;
  }
  const int n = static_cast<int>(store.NumSpheres());
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(| : moved) if (n > 4000)
  for (int s = 0; s < n; ++s) {
    moved |= (store.sphere_world[s].centre - sphere_reference_[s]).squaredNorm() > limit2;
  }
  return moved != 0;
}

}  // namespace seedbed::collision
