#include "seedbed/collision/broadphase.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "seedbed/collision/bullet.h"
#include "seedbed/core/error.h"
#include "seedbed/particles/particle_store.h"

namespace seedbed::collision {

namespace {

// Collision groups (bits above Bullet's predefined filters): a ghost meets only real clumps.
constexpr int kReal = 1 << 8;
constexpr int kGhost = 1 << 9;
int MaskOf(int group) { return group == kReal ? (kReal | kGhost) : kReal; }

struct Body {
  std::unique_ptr<btCollisionObject> object;
  std::unique_ptr<btCollisionObject> ghost;
  std::unique_ptr<btCollisionShape> shape;
  std::vector<std::unique_ptr<btSphereShape>> children;
  Aabb placed;    // box in broadphase coordinates
  int image = 0;  // periods subtracted to place it
};

// Removes every pair from a pair cache at once (removing objects one by one makes Bullet scan
// all pairs for each of them).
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

}  // namespace

struct Broadphase::Impl {
  Options options;
  btDefaultCollisionConfiguration configuration{SmallPools()};
  btCollisionDispatcher dispatcher{&configuration};
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btCollisionWorld> world;
  int capacity = 0;
  std::vector<Body> clumps;
  int num_ghosts = 0;

  explicit Impl(const Options& o) : options(o) { Create(1024); }

  ~Impl() { Clear(); }

  // Takes every object out of Bullet's world (pairs first, in one sweep).
  std::vector<btCollisionObject*> Clear() {
    std::vector<btCollisionObject*> objects;
    if (!world) return objects;
    RemoveAll remove_all;
    broadphase->getOverlappingPairCache()->processAllOverlappingPairs(&remove_all, &dispatcher);
    for (int i = world->getNumCollisionObjects() - 1; i >= 0; --i) {
      objects.push_back(world->getCollisionObjectArray()[i]);
      world->removeCollisionObject(objects.back());
    }
    std::reverse(objects.begin(), objects.end());
    return objects;
  }

  // (Re)creates Bullet's broadphase. Sweep-and-prune preallocates `capacity` handles; when the
  // clumps and ghosts outgrow it, every object moves to a new, larger one.
  void Create(int needed) {
    std::vector<btCollisionObject*> objects = Clear();
    world.reset();
    if (options.algorithm == BroadphaseAlgorithm::kDynamicTree) {
      broadphase = std::make_unique<btDbvtBroadphase>();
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
    for (auto* object : objects) {
      const int group = object->getUserIndex3();
      world->addCollisionObject(object, group, MaskOf(group));
    }
  }

  void Place(btCollisionObject* object, const Aabb& box) {
    btBroadphaseProxy* proxy = object->getBroadphaseHandle();
    if (options.algorithm == BroadphaseAlgorithm::kDynamicTree) {
      // The forced update keeps the tree leaf exactly equal to the box (the plain setAabb keeps
      // an enlarged leaf when the new box fits inside the old one).
      static_cast<btDbvtBroadphase*>(broadphase.get())
          ->setAabbForceUpdate(proxy, ToBt(box.lo), ToBt(box.hi), &dispatcher);
    } else {
      broadphase->setAabb(proxy, ToBt(box.lo), ToBt(box.hi), &dispatcher);
    }
  }

  std::unique_ptr<btCollisionObject> NewObject(btCollisionShape* shape, int index, int group,
                                               const btTransform& pose) {
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape);
    // Placed before insertion: sweep-and-prune inserts by sorting, so an object inserted at the
    // origin and moved later would first overlap everything else inserted there.
    object->setWorldTransform(pose);
    object->setUserIndex(index);
    object->setUserIndex3(group);
    world->addCollisionObject(object.get(), group, MaskOf(group));
    return object;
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
    body.placed = box;
    Place(body.object.get(), box);
    if (need_ghost) {
      if (!body.ghost) {
        btTransform pose = body.object->getWorldTransform();
        pose.setOrigin(ToBt(0.5 * (box.lo + box.hi) - period));
        body.ghost = NewObject(body.shape.get(), i, kGhost, pose);
        ++num_ghosts;
      }
      Place(body.ghost.get(), box.Shifted(-period));
    } else if (body.ghost) {
      world->removeCollisionObject(body.ghost.get());
      body.ghost.reset();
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
  for (int i = static_cast<int>(m.clumps.size()); i < n; ++i) {
    Body body;
    const int s0 = store.first_sphere[i], s1 = store.first_sphere[i + 1];
    if (s1 - s0 == 1 && store.sphere_offset[s0].isZero(0.0)) {
      body.shape = std::make_unique<btSphereShape>(store.sphere_radius[s0]);
    } else {
      auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false, s1 - s0);
      for (int s = s0; s < s1; ++s) {
        body.children.push_back(std::make_unique<btSphereShape>(store.sphere_radius[s]));
        btTransform local;
        local.setIdentity();
        local.setOrigin(ToBt(store.sphere_offset[s]));
        compound->addChildShape(local, body.children.back().get());
      }
      compound->setMargin(0);  // boxes are the exact union of the child spheres
      body.shape = std::move(compound);
    }
    body.object =
        m.NewObject(body.shape.get(), i, kReal, ToBt(store.position[i], store.orientation[i]));
    m.clumps.push_back(std::move(body));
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
      if (body.ghost) m.world->removeCollisionObject(body.ghost.get()), --m.num_ghosts;
      m.world->removeCollisionObject(body.object.get());
      continue;
    }
    body.object->setUserIndex(map[i]);
    if (body.ghost) body.ghost->setUserIndex(map[i]);
    kept.push_back(std::move(body));
  }
  m.clumps = std::move(kept);
}

void Broadphase::FindPairs(std::span<const Aabb> boxes, std::span<const int> changed,
                           double ghost_margin, std::vector<BodyPair>& out) {
  Impl& m = *impl_;
  if (boxes.size() != m.clumps.size()) {
    throw InternalError("Broadphase::FindPairs: clump count differs from SyncBodies");
  }
  for (int i : changed) m.Update(i, boxes[i], ghost_margin);
  m.broadphase->calculateOverlappingPairs(&m.dispatcher);

  const int axis = m.options.periodic.axis;
  const double length = m.options.periodic.Length();
  out.clear();
  btBroadphasePairArray& pairs = m.broadphase->getOverlappingPairCache()->getOverlappingPairArray();
  out.reserve(pairs.size());
  for (int k = 0; k < pairs.size(); ++k) {
    const auto* oa = static_cast<const btCollisionObject*>(pairs[k].m_pProxy0->m_clientObject);
    const auto* ob = static_cast<const btCollisionObject*>(pairs[k].m_pProxy1->m_clientObject);
    auto describe = [&](const btCollisionObject* o, int& body, int& image, Aabb& box) {
      const Body& b = m.clumps[o->getUserIndex()];
      const bool ghost = o->getUserIndex3() == kGhost;
      body = o->getUserIndex();
      image = b.image + (ghost ? 1 : 0);
      box = b.placed;
      if (ghost) box.lo[axis] -= length, box.hi[axis] -= length;
    };
    BodyPair p;
    Aabb box_a, box_b;
    describe(oa, p.a, p.image_a, box_a);
    describe(ob, p.b, p.image_b, box_b);
    // The dynamic tree removes pairs that stopped overlapping only gradually: check exactly.
    if (p.a == p.b || !box_a.Overlaps(box_b)) continue;
    if (p.a > p.b) std::swap(p.a, p.b), std::swap(p.image_a, p.image_b);
    out.push_back(p);
  }
}

double Broadphase::BulletPenetration(const particles::ParticleStore& store, int clump_a,
                                     int clump_b) {
  Impl& m = *impl_;
  btCollisionObject* a = m.clumps.at(clump_a).object.get();
  btCollisionObject* b = m.clumps.at(clump_b).object.get();
  a->setWorldTransform(ToBt(store.position[clump_a], store.orientation[clump_a]));
  b->setWorldTransform(ToBt(store.position[clump_b], store.orientation[clump_b]));
  struct Deepest : btCollisionWorld::ContactResultCallback {
    double depth = 0;
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      depth = std::max(depth, -static_cast<double>(cp.getDistance()));
      return 0;
    }
  } callback;
  m.world->contactPairTest(a, b, callback);
  return callback.depth;
}

}  // namespace seedbed::collision
