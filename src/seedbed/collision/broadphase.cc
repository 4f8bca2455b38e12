#include "seedbed/collision/broadphase.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionShapes/btEmptyShape.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "seedbed/collision/bullet.h"
#include "seedbed/core/error.h"
#include "seedbed/particles/particle_store.h"

namespace seedbed::collision {

namespace {

// Collision groups (bits above Bullet's predefined filters).
constexpr int kRealClump = 1 << 8;
constexpr int kGhostClump = 1 << 9;
constexpr int kRealGeometry = 1 << 10;
constexpr int kGhostGeometry = 1 << 11;
constexpr int kAllGroups = kRealClump | kGhostClump | kRealGeometry | kGhostGeometry;

int MaskOf(int group) {
  switch (group) {
    case kRealClump:
      return kAllGroups;
    case kGhostClump:
      return kRealClump | kRealGeometry;
    case kRealGeometry:
      return kRealClump | kGhostClump;
    default:
      return kRealClump;
  }
}

struct Body {
  std::unique_ptr<btCollisionObject> object;
  std::unique_ptr<btCollisionObject> ghost;
  std::unique_ptr<btCollisionShape> shape;
  std::vector<std::unique_ptr<btSphereShape>> children;
  Aabb placed;         // box in broadphase coordinates
  int image = 0;       // periods subtracted to place it
  bool spans = false;  // spans the whole period (no wrap, no ghost)
};

}  // namespace

struct Broadphase::Impl {
  Options options;
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btCollisionWorld> world;
  int capacity = 0;
  btEmptyShape empty_shape;
  std::vector<Body> clumps;
  std::vector<Body> geometries;
  int num_ghosts = 0;

  explicit Impl(const Options& o) : options(o) { Create(1024); }

  // (Re)creates Bullet's broadphase. Sweep-and-prune preallocates `capacity` handles; when the
  // bodies and ghosts outgrow it, every object moves to a new, larger one.
  void Create(int needed) {
    std::vector<btCollisionObject*> objects;
    if (world) {
      for (int i = 0; i < world->getNumCollisionObjects(); ++i) {
        objects.push_back(world->getCollisionObjectArray()[i]);
      }
      for (auto* object : objects) world->removeCollisionObject(object);
    }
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

  void Reserve(int bodies) {
    if (bodies > capacity) Create(bodies);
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

  std::unique_ptr<btCollisionObject> NewObject(btCollisionShape* shape, int index, bool ghost,
                                               int group) {
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape);
    object->setUserIndex(index);
    object->setUserIndex2(ghost ? 1 : 0);
    object->setUserIndex3(group);
    world->addCollisionObject(object.get(), group, MaskOf(group));
    return object;
  }

  void Update(std::vector<Body>& bodies, std::span<const Aabb> boxes, bool geometry,
              double ghost_margin) {
    const PeriodicAxis& per = options.periodic;
    const int ghost_group = geometry ? kGhostGeometry : kGhostClump;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      Body& body = bodies[i];
      Aabb box = boxes[i];
      body.image = 0;
      body.spans = false;
      bool need_ghost = false;
      Vec3 period = Vec3::Zero();
      if (per.Enabled()) {
        const int ax = per.axis;
        const double length = per.Length();
        period[ax] = length;
        if (box.lo[ax] <= per.lo - ghost_margin && box.hi[ax] >= per.hi + ghost_margin) {
          body.spans = true;
        } else {
          const double centre = 0.5 * (box.lo[ax] + box.hi[ax]);
          body.image = static_cast<int>(std::floor((centre - per.lo) / length));
          box = box.Shifted(-body.image * period);
          need_ghost = box.hi[ax] > per.hi - ghost_margin;
        }
      }
      body.placed = box;
      Place(body.object.get(), box);
      if (need_ghost) {
        if (!body.ghost) {
          body.ghost = NewObject(body.shape ? body.shape.get() : &empty_shape, static_cast<int>(i),
                                 true, ghost_group);
        }
        Place(body.ghost.get(), box.Shifted(-period));
        ++num_ghosts;
      } else if (body.ghost) {
        world->removeCollisionObject(body.ghost.get());
        body.ghost.reset();
      }
    }
  }
};

Broadphase::Broadphase(const Options& options) : impl_(std::make_unique<Impl>(options)) {
  const auto& p = options.periodic;
  if (p.Enabled() && !(p.hi > p.lo)) Fail("periodic axis: upper bound must exceed the lower bound");
}

Broadphase::~Broadphase() {
  for (auto* list : {&impl_->clumps, &impl_->geometries}) {
    for (auto& body : *list) {
      if (body.ghost) impl_->world->removeCollisionObject(body.ghost.get());
      impl_->world->removeCollisionObject(body.object.get());
    }
  }
}

const Broadphase::Options& Broadphase::options() const { return impl_->options; }
int Broadphase::NumGhosts() const { return impl_->num_ghosts; }

void Broadphase::SyncBodies(const particles::ParticleStore& store, int num_geometries) {
  Impl& m = *impl_;
  const int n = static_cast<int>(store.NumClumps());
  if (static_cast<int>(m.clumps.size()) > n) {
    throw InternalError("Broadphase::SyncBodies: clumps were removed without RemoveClumps");
  }
  m.Reserve(2 * (n + num_geometries) + 64);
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
      body.shape = std::move(compound);
    }
    body.object = m.NewObject(body.shape.get(), i, false, kRealClump);
    body.object->setWorldTransform(ToBt(store.position[i], store.orientation[i]));
    m.clumps.push_back(std::move(body));
  }
  while (static_cast<int>(m.geometries.size()) < num_geometries) {
    Body body;
    body.object =
        m.NewObject(&m.empty_shape, static_cast<int>(m.geometries.size()), false, kRealGeometry);
    m.geometries.push_back(std::move(body));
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
      if (body.ghost) m.world->removeCollisionObject(body.ghost.get());
      m.world->removeCollisionObject(body.object.get());
      continue;
    }
    body.object->setUserIndex(map[i]);
    if (body.ghost) body.ghost->setUserIndex(map[i]);
    kept.push_back(std::move(body));
  }
  m.clumps = std::move(kept);
}

void Broadphase::FindPairs(std::span<const Aabb> clump_boxes, std::span<const Aabb> geometry_boxes,
                           double ghost_margin, std::vector<BodyPair>& out) {
  Impl& m = *impl_;
  if (clump_boxes.size() != m.clumps.size() || geometry_boxes.size() != m.geometries.size()) {
    throw InternalError("Broadphase::FindPairs: body counts differ from SyncBodies");
  }
  m.num_ghosts = 0;
  m.Update(m.clumps, clump_boxes, false, ghost_margin);
  m.Update(m.geometries, geometry_boxes, true, ghost_margin);
  m.broadphase->calculateOverlappingPairs(&m.dispatcher);

  const int n_clumps = static_cast<int>(m.clumps.size());
  const int axis = m.options.periodic.axis;
  const double length = m.options.periodic.Length();
  out.clear();
  btBroadphasePairArray& pairs = m.broadphase->getOverlappingPairCache()->getOverlappingPairArray();
  out.reserve(pairs.size());
  for (int k = 0; k < pairs.size(); ++k) {
    const auto* oa = static_cast<const btCollisionObject*>(pairs[k].m_pProxy0->m_clientObject);
    const auto* ob = static_cast<const btCollisionObject*>(pairs[k].m_pProxy1->m_clientObject);
    auto describe = [&](const btCollisionObject* o, int& body, int& image, Aabb& box) {
      const bool geometry = (o->getUserIndex3() & (kRealGeometry | kGhostGeometry)) != 0;
      const Body& b = geometry ? m.geometries[o->getUserIndex()] : m.clumps[o->getUserIndex()];
      const bool ghost = o->getUserIndex2() != 0;
      body = o->getUserIndex() + (geometry ? n_clumps : 0);
      image = b.image + (ghost ? 1 : 0);
      box = b.placed;
      if (ghost) box.lo[axis] -= length, box.hi[axis] -= length;
    };
    BodyPair p;
    Aabb box_a, box_b;
    describe(oa, p.a, p.image_a, box_a);
    describe(ob, p.b, p.image_b, box_b);
    // The dynamic tree removes pairs that stopped overlapping only gradually: check exactly.
    if (!box_a.Overlaps(box_b)) continue;
    if (p.a == p.b) continue;  // a body and its own ghost
    if (p.a > p.b) std::swap(p.a, p.b), std::swap(p.image_a, p.image_b);
    out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const BodyPair& x, const BodyPair& y) {
    return std::tie(x.a, x.b, x.image_a, x.image_b) < std::tie(y.a, y.b, y.image_a, y.image_b);
  });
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
