#include "seedbed/collision/broadphase.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

#include "seedbed/collision/bullet.h"
#include "seedbed/core/error.h"
#include "seedbed/particles/particle_store.h"

namespace seedbed::collision {

namespace {

// Bullet's aligned allocations go straight to malloc, which aligns to 16 bytes already: Bullet's
// default adds a pointer and the alignment to every block (a 88-byte tree node took a 128-byte
// chunk instead of 96). Installed before main, before any Bullet object exists; every block is
// freed with free().
void* BulletAlloc(std::size_t size, int alignment) {
  if (alignment <= static_cast<int>(alignof(std::max_align_t))) return std::malloc(size);
  const auto a = static_cast<std::size_t>(alignment);
  return std::aligned_alloc(a, (size + a - 1) / a * a);
}
void BulletFree(void* block) { std::free(block); }
[[maybe_unused]] const bool kBulletAllocatorSet = [] {
  btAlignedAllocSetCustomAligned(&BulletAlloc, &BulletFree);
  return true;
}();

// Collision groups of sweep-and-prune's proxies (bits above Bullet's predefined filters): a
// ghost meets only real clumps. The tree's traversal filters ghost pairs itself.
constexpr int kReal = 1 << 8;
constexpr int kGhost = 1 << 9;
int MaskOf(int group) { return group == kReal ? (kReal | kGhost) : kReal; }

// A clump in Bullet: a leaf of the tree (btDbvtNode) or a sweep-and-prune proxy
// (btBroadphaseProxy) holding its box in broadphase coordinates, and a ghost one period below
// while it is near the seam. The leaf's data (the proxy's client pointer) encodes the clump
// index and whether it is the ghost: 2 * index + ghost + 1 (never null). The box is read back
// from Bullet, which holds it exactly as given: no copy is kept here.
struct Body {
  void* proxy = nullptr;
  void* ghost = nullptr;
  int image = 0;  // periods subtracted to place it
};

void* Encode(int index, bool ghost) {
  return reinterpret_cast<void*>(static_cast<std::intptr_t>(2 * index + (ghost ? 1 : 0) + 1));
}
int DecodeIndex(const void* client) {
  return static_cast<int>((reinterpret_cast<std::intptr_t>(client) - 1) / 2);
}
bool DecodeGhost(const void* client) {
  return ((reinterpret_cast<std::intptr_t>(client) - 1) & 1) != 0;
}

// Removes every pair from sweep-and-prune's pair cache at once (removing proxies one by one
// makes Bullet scan all pairs for each of them).
struct RemoveAll : btOverlapCallback {
  bool processOverlap(btBroadphasePair&) override { return true; }
};

// Bullet's narrowphase runs only for the cross-check BulletPenetration, so its pools for contact
// manifolds and collision algorithms (4096 of each by default, 6.4 MB) are kept small; Bullet
// falls back to the heap when they run out.
btDefaultCollisionConstructionInfo SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 16;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 16;
  return info;
}

// The shape of clump i as Bullet sees it: a sphere for a single centred sphere, else a compound
// of spheres with zero margin (the union of the child spheres exactly).
struct ClumpShape {
  std::unique_ptr<btCollisionShape> shape;
  std::vector<std::unique_ptr<btSphereShape>> children;
};

ClumpShape MakeClumpShape(const particles::ParticleStore& store, int i) {
  ClumpShape out;
  const int s0 = store.first_sphere[i], s1 = store.first_sphere[i + 1];
  if (s1 - s0 == 1 && store.sphere_offset[s0].isZero(0.0)) {
    out.shape = std::make_unique<btSphereShape>(store.sphere_radius[s0]);
    return out;
  }
  auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false, s1 - s0);
  for (int s = s0; s < s1; ++s) {
    out.children.push_back(std::make_unique<btSphereShape>(store.sphere_radius[s]));
    btTransform local;
    local.setIdentity();
    local.setOrigin(ToBt(store.sphere_offset[s]));
    compound->addChildShape(local, out.children.back().get());
  }
  compound->setMargin(0);
  out.shape = std::move(compound);
  return out;
}

}  // namespace

struct Broadphase::Impl {
  Options options;
  btDefaultCollisionConfiguration configuration{SmallPools()};
  btCollisionDispatcher dispatcher{&configuration};
  // The dynamic tree is Bullet's btDbvt itself, the tree of btDbvtBroadphase without its proxy
  // objects (143 bytes per clump in the double-precision build) and pair cache: the pairs are
  // visited straight from the tree (FindPairs) or found by box queries of it (FindPairsOf).
  bool use_tree = false;
  btDbvt tree;
  // Sweep-and-prune, or (with the tree) an empty btDbvtBroadphase on Bullet's null pair cache
  // that only the collision world of BulletPenetration stands on.
  btNullPairCache null_pairs;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btCollisionWorld> world;  // for BulletPenetration only; holds no objects
  int capacity = 0;
  std::vector<Body> clumps;
  int num_ghosts = 0;

  explicit Impl(const Options& o) : options(o) {
    use_tree = options.algorithm == BroadphaseAlgorithm::kDynamicTree;
    Create(1024);
  }

  ~Impl() { Clear(); }

  // Destroys every proxy (sweep-and-prune: the pairs first, in one sweep).
  void Clear() {
    if (use_tree) {
      tree.clear();
      for (Body& body : clumps) body.proxy = body.ghost = nullptr;
      return;
    }
    if (!broadphase) return;
    RemoveAll remove_all;
    broadphase->getOverlappingPairCache()->processAllOverlappingPairs(&remove_all, &dispatcher);
    for (Body& body : clumps) {
      if (body.ghost) Destroy(body.ghost), body.ghost = nullptr;
      if (body.proxy) Destroy(body.proxy), body.proxy = nullptr;
    }
  }

  // Creates Bullet's broadphase. Sweep-and-prune preallocates `capacity` handles; when the
  // clumps and ghosts outgrow it, every proxy moves to a new, larger one (the tree never does).
  void Create(int needed) {
    std::vector<Aabb> boxes(clumps.size()), ghost_boxes(clumps.size());
    std::vector<std::uint8_t> ghosted(clumps.size());
    for (std::size_t i = 0; i < clumps.size(); ++i) {
      boxes[i] = BoxOf(clumps[i].proxy);
      ghosted[i] = clumps[i].ghost != nullptr;
      if (ghosted[i]) ghost_boxes[i] = BoxOf(clumps[i].ghost);
    }
    Clear();
    world.reset();
    if (use_tree) {
      broadphase = std::make_unique<btDbvtBroadphase>(&null_pairs);
      capacity = std::numeric_limits<int>::max();
    } else {
      capacity = std::max(1024, 2 * needed);
      const Aabb& w = options.world;
      const Vec3 pad = (w.hi - w.lo) * 0.05 + Vec3::Constant(0.01);
      // The ray-cast accelerator (a second, Dbvt copy of every proxy) is not needed.
      broadphase = std::make_unique<bt32BitAxisSweep3>(
          ToBt(w.lo - pad), ToBt(w.hi + pad), static_cast<unsigned>(capacity), nullptr, true);
    }
    world = std::make_unique<btCollisionWorld>(&dispatcher, broadphase.get(), &configuration);
    for (std::size_t i = 0; i < clumps.size(); ++i) {
      const int index = static_cast<int>(i);
      clumps[i].proxy = NewProxy(boxes[i], index, false);
      if (ghosted[i]) clumps[i].ghost = NewProxy(ghost_boxes[i], index, true);
    }
  }

  void* NewProxy(const Aabb& box, int index, bool ghost) {
    if (use_tree)
      return tree.insert(btDbvtVolume::FromMM(ToBt(box.lo), ToBt(box.hi)), Encode(index, ghost));
    const int group = ghost ? kGhost : kReal;
    btBroadphaseProxy* proxy =
        broadphase->createProxy(ToBt(box.lo), ToBt(box.hi), SPHERE_SHAPE_PROXYTYPE,
                                Encode(index, ghost), group, MaskOf(group), &dispatcher);
    // Sweep-and-prune keeps the box it is given only from the first setAabb on.
    proxy->m_aabbMin = ToBt(box.lo);
    proxy->m_aabbMax = ToBt(box.hi);
    return proxy;
  }

  void Destroy(void* handle) {
    if (use_tree) {
      tree.remove(static_cast<btDbvtNode*>(handle));
    } else {
      broadphase->destroyProxy(static_cast<btBroadphaseProxy*>(handle), &dispatcher);
    }
  }

  void Place(void* handle, const Aabb& box) {
    if (use_tree) {
      // Removed and reinserted with exactly this box, as btDbvtBroadphase's forced update does
      // (its plain update keeps an enlarged leaf when the new box fits inside the old one).
      btDbvtVolume volume = btDbvtVolume::FromMM(ToBt(box.lo), ToBt(box.hi));
      tree.update(static_cast<btDbvtNode*>(handle), volume);
    } else {
      broadphase->setAabb(static_cast<btBroadphaseProxy*>(handle), ToBt(box.lo), ToBt(box.hi),
                          &dispatcher);
    }
  }

  const void* ClientOf(const void* handle) const {
    return use_tree ? static_cast<const btDbvtNode*>(handle)->data
                    : static_cast<const btBroadphaseProxy*>(handle)->m_clientObject;
  }
  void SetClient(void* handle, void* client) {
    if (use_tree) {
      static_cast<btDbvtNode*>(handle)->data = client;
    } else {
      static_cast<btBroadphaseProxy*>(handle)->m_clientObject = client;
    }
  }
  Aabb BoxOf(const void* handle) const {
    if (use_tree) {
      const btDbvtVolume& v = static_cast<const btDbvtNode*>(handle)->volume;
      return {FromBt(v.Mins()), FromBt(v.Maxs())};
    }
    const auto* proxy = static_cast<const btBroadphaseProxy*>(handle);
    return {FromBt(proxy->m_aabbMin), FromBt(proxy->m_aabbMax)};
  }

  // The clump, image and box (broadphase coordinates) a proxy stands for.
  void Describe(const void* handle, int& body, int& image, Aabb& box) const {
    const void* client = ClientOf(handle);
    body = DecodeIndex(client);
    image = clumps[body].image + (DecodeGhost(client) ? 1 : 0);
    box = BoxOf(handle);
  }

  // Hands the pair of two proxies to `visit` unless it is no pair of clumps: a clump with its own
  // ghost, ghost with ghost, or boxes that do not overlap exactly (sweep-and-prune's pair cache
  // drops pairs that stopped overlapping only gradually).
  bool Report(const void* handle_a, const void* handle_b,
              const std::function<void(const BodyPair&)>& visit) const {
    if (DecodeGhost(ClientOf(handle_a)) && DecodeGhost(ClientOf(handle_b))) return false;
    BodyPair p;
    Aabb box_a, box_b;
    Describe(handle_a, p.a, p.image_a, box_a);
    Describe(handle_b, p.b, p.image_b, box_b);
    if (p.a == p.b || !box_a.Overlaps(box_b)) return false;
    if (p.a > p.b) std::swap(p.a, p.b), std::swap(p.image_a, p.image_b);
    visit(p);
    return true;
  }

  void UpdateChanged(std::span<const int> changed, const Broadphase::BoxOf& box_of,
                     double ghost_margin, const char* caller) {
    for (int i : changed) {
      if (i < 0 || static_cast<std::size_t>(i) >= clumps.size()) {
        throw InternalError(std::string("Broadphase::") + caller +
                            ": a changed clump is not in SyncBodies");
      }
      Update(i, box_of(i), ghost_margin);
    }
  }

  void Update(int i, const Aabb& target, double ghost_margin) {
    const PeriodicAxis& per = options.periodic;
    Body& body = clumps[i];
    Aabb box = target;
    body.image = 0;
    bool need_ghost = false;
    Vec3 period = Vec3::Zero();
    if (per.Enabled()) {
      const int ax = per.axis;
      period[ax] = per.Length();
      const double centre = 0.5 * (box.lo[ax] + box.hi[ax]);
      body.image = static_cast<int>(std::floor((centre - per.lo) / per.Length()));
      box = box.Shifted(-body.image * period);
      need_ghost = box.hi[ax] > per.hi - ghost_margin;
    }
    Place(body.proxy, box);
    if (need_ghost) {
      if (!body.ghost) {
        // Created at its place: sweep-and-prune inserts by sorting, so a proxy inserted
        // elsewhere and moved later would first overlap everything on its way.
        body.ghost = NewProxy(box.Shifted(-period), i, true);
        ++num_ghosts;
      } else {
        Place(body.ghost, box.Shifted(-period));
      }
    } else if (body.ghost) {
      Destroy(body.ghost);
      body.ghost = nullptr;
      --num_ghosts;
    }
  }
};

Broadphase::Broadphase(const Options& options) : impl_(std::make_unique<Impl>(options)) {
  const auto& p = options.periodic;
  if (p.Enabled() && !(p.hi > p.lo)) Fail("periodic axis: upper bound must exceed the lower bound");
}

Broadphase::~Broadphase() = default;

const Broadphase::Options& Broadphase::options() const { return impl_->options; }
int Broadphase::NumGhosts() const { return impl_->num_ghosts; }

void Broadphase::SyncBodies(const particles::ParticleStore& store) {
  Impl& m = *impl_;
  const int n = static_cast<int>(store.NumClumps());
  if (static_cast<int>(m.clumps.size()) > n) {
    throw InternalError("Broadphase::SyncBodies: clumps were removed without RemoveClumps");
  }
  if (2 * n + 64 > m.capacity) m.Create(2 * n + 64);
  // Grown by a quarter at a time, not doubled.
  if (static_cast<std::size_t>(n) > m.clumps.capacity()) {
    m.clumps.reserve(std::max<std::size_t>(n, m.clumps.capacity() + m.clumps.capacity() / 4));
  }
  for (int i = static_cast<int>(m.clumps.size()); i < n; ++i) {
    // Placed at the clump's bounding sphere until the first FindPairs gives its box.
    const Vec3 r = Vec3::Constant(store.bounding_radius[i]);
    Body body;
    body.proxy = m.NewProxy({store.position[i] - r, store.position[i] + r}, i, false);
    m.clumps.push_back(body);
  }
}

void Broadphase::RemoveClumps(std::span<const int> map) {
  Impl& m = *impl_;
  if (map.size() != m.clumps.size()) throw InternalError("Broadphase::RemoveClumps: bad map size");
  std::vector<Body> kept;
  kept.reserve(m.clumps.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    Body& body = m.clumps[i];
    if (map[i] < 0) {
      if (body.ghost) m.Destroy(body.ghost), --m.num_ghosts;
      m.Destroy(body.proxy);
      continue;
    }
    m.SetClient(body.proxy, Encode(map[i], false));
    if (body.ghost) m.SetClient(body.ghost, Encode(map[i], true));
    kept.push_back(body);
  }
  m.clumps = std::move(kept);
}

std::size_t Broadphase::FindPairs(std::span<const int> changed, const BoxOf& box_of,
                                  double ghost_margin,
                                  const std::function<void(const BodyPair&)>& visit) {
  Impl& m = *impl_;
  m.UpdateChanged(changed, box_of, ghost_margin, "FindPairs");
  std::size_t found = 0;
  if (m.use_tree) {
    // Every pair of overlapping leaves, from Bullet's tree traversal (each pair once). The tree
    // is tidied a little first, as btDbvtBroadphase's pair update would do.
    struct Visitor : btDbvt::ICollide {
      const Impl* m = nullptr;
      const std::function<void(const BodyPair&)>* visit = nullptr;
      std::size_t found = 0;
      void Process(const btDbvtNode* a, const btDbvtNode* b) override {
        found += m->Report(a, b, *visit);
      }
    } visitor;
    visitor.m = &m;
    visitor.visit = &visit;
    m.tree.optimizeIncremental(1);
    m.tree.collideTTpersistentStack(m.tree.m_root, m.tree.m_root, visitor);
    return visitor.found;
  }
  m.broadphase->calculateOverlappingPairs(&m.dispatcher);
  btBroadphasePairArray& pairs = m.broadphase->getOverlappingPairCache()->getOverlappingPairArray();
  for (int k = 0; k < pairs.size(); ++k) {
    found += m.Report(pairs[k].m_pProxy0, pairs[k].m_pProxy1, visit);
  }
  return found;
}

bool Broadphase::SupportsQueries() const {
  return impl_->options.algorithm == BroadphaseAlgorithm::kDynamicTree;
}

std::size_t Broadphase::FindPairsOf(std::span<const int> changed, const BoxOf& box_of,
                                    std::span<const int> moved, std::span<const char> is_moved,
                                    double ghost_margin,
                                    const std::function<void(int, const BodyPair&)>& visit) {
  Impl& m = *impl_;
  if (!SupportsQueries()) throw InternalError("Broadphase::FindPairsOf: needs the dynamic tree");
  if (is_moved.size() != m.clumps.size()) {
    throw InternalError("Broadphase::FindPairsOf: clump count differs from SyncBodies");
  }
  m.UpdateChanged(changed, box_of, ghost_margin, "FindPairsOf");
  // The queries only read the tree (btDbvt::collideTV keeps its stack locally), so the threads
  // share them, each a contiguous block of the moved clumps, and hand over what they find.
  struct Collect : btDbvt::ICollide {
    std::vector<const btDbvtNode*> hits;
    void Process(const btDbvtNode* leaf) override { hits.push_back(leaf); }
  };
  const int n = static_cast<int>(moved.size());
  std::size_t found = 0;
#pragma omp parallel reduction(+ : found) if (n > 128)
  {
    const int threads = omp_get_num_threads(), t = omp_get_thread_num();
    Collect collect;
    const int lo = static_cast<int>(static_cast<std::int64_t>(n) * t / threads);
    const int hi = static_cast<int>(static_cast<std::int64_t>(n) * (t + 1) / threads);
    for (int k = lo; k < hi; ++k) {
      const int i = moved[k];
      const Body& body = m.clumps[i];
      for (const void* own : {body.proxy, body.ghost}) {
        if (!own) continue;
        const bool own_ghost = own == body.ghost;
        int self, image_a;
        Aabb box_a;
        m.Describe(own, self, image_a, box_a);
        collect.hits.clear();
        m.tree.collideTV(m.tree.m_root, btDbvtVolume::FromMM(ToBt(box_a.lo), ToBt(box_a.hi)),
                         collect);
        for (const btDbvtNode* other : collect.hits) {
          BodyPair p;
          Aabb box_b;
          m.Describe(other, p.b, p.image_b, box_b);
          const int j = p.b;
          // The clump itself, ghost against ghost (FindPairs' collision groups), and the pairs
          // of two moved clumps from the second of them are left out.
          if (j == i || (own_ghost && DecodeGhost(other->data))) continue;
          if (is_moved[j] && j < i) continue;
          if (!box_a.Overlaps(box_b)) continue;
          p.a = i, p.image_a = image_a;
          if (p.a > p.b) std::swap(p.a, p.b), std::swap(p.image_a, p.image_b);
          visit(t, p);
          ++found;
        }
      }
    }
  }
  return found;
}

double Broadphase::BulletPenetration(const particles::ParticleStore& store, int clump_a,
                                     int clump_b) {
  Impl& m = *impl_;
  if (clump_a < 0 || clump_b < 0 || clump_a >= static_cast<int>(store.NumClumps()) ||
      clump_b >= static_cast<int>(store.NumClumps())) {
    throw InternalError("Broadphase::BulletPenetration: no such clump");
  }
  // Collision objects with the clumps' shapes are made for this test only (a standing object
  // per clump would cost 780 bytes per sphere for nothing else).
  const ClumpShape shape_a = MakeClumpShape(store, clump_a);
  const ClumpShape shape_b = MakeClumpShape(store, clump_b);
  btCollisionObject a, b;
  a.setCollisionShape(shape_a.shape.get());
  b.setCollisionShape(shape_b.shape.get());
  a.setWorldTransform(ToBt(store.position[clump_a], store.orientation[clump_a]));
  b.setWorldTransform(ToBt(store.position[clump_b], store.orientation[clump_b]));
  struct Deepest : btCollisionWorld::ContactResultCallback {
    double depth = 0;
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      depth = std::max(depth, -static_cast<double>(cp.getDistance()));
      return 0;
    }
  } callback;
  m.world->contactPairTest(&a, &b, callback);
  return callback.depth;
}

}  // namespace seedbed::collision
