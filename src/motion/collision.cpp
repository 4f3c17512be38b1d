#include "robopack/motion/collision.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/convex_hull.hpp"
#include "robopack/robot/kinematics.hpp"

#include <fcl/math/bv/AABB.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>

namespace robopack::motion {
namespace {

// What an FCL object stands for; its address is the object's user data.
struct ObjectInfo {
  int link = -1;        // robot link index; -1 for world boxes
  std::string name;
};

struct RobotObject {
  int link = 0;
  int shape = -1;  // index among the link's shapes (-1: a held item)
  Pose X_link_shape = Pose::Identity();
  std::unique_ptr<fcl::CollisionObjectd> object;
  std::unique_ptr<ObjectInfo> info;
};

// A mesh link as FCL sees it: the convex hull of its mesh grown by the margin (grow_hull():
// conservative, at most 1.26 margin beyond the hull), shared by every world (the hulls of a
// mesh and margin are computed once per process).
std::shared_ptr<fcl::CollisionGeometryd> mesh_geometry(const std::shared_ptr<const robot::Mesh>& mesh, double margin) {
  static std::mutex mutex;
  static std::map<std::pair<const robot::Mesh*, double>,
                  std::pair<std::shared_ptr<const robot::Mesh>, std::shared_ptr<fcl::CollisionGeometryd>>>
      cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& entry = cache[{mesh.get(), margin}];
  if (!entry.second) {
    const robot::ConvexHull h = robot::grow_hull(robot::convex_hull(mesh->vertices), margin);
    auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(h.vertices.begin(), h.vertices.end());
    auto faces = std::make_shared<std::vector<int>>();
    for (const auto& t : h.triangles) faces->insert(faces->end(), {3, t.x(), t.y(), t.z()});
    entry = {mesh, std::make_shared<fcl::Convexd>(vertices, static_cast<int>(h.triangles.size()), faces)};
  }
  return entry.second;
}

std::shared_ptr<fcl::CollisionGeometryd> make_geometry(const robot::Shape& s, double margin) {
  switch (s.kind) {
    case robot::Shape::Kind::Mesh:
      return mesh_geometry(s.mesh, margin);
    case robot::Shape::Kind::Sphere:
      return std::make_shared<fcl::Sphered>(s.size.x() + margin);
    case robot::Shape::Kind::Cylinder:
      return std::make_shared<fcl::Cylinderd>(s.size.x() + margin, s.size.y() + 2 * margin);
    case robot::Shape::Kind::Capsule:
      return std::make_shared<fcl::Capsuled>(s.size.x() + margin, s.size.y());
    case robot::Shape::Kind::Box:
      return std::make_shared<fcl::Boxd>(s.size + Vec3::Constant(2 * margin));
  }
  return nullptr;
}

}  // namespace

void CollisionOptions::validate() const {
  if (!(link_margin >= 0)) throw Error("collision.link_margin: must be >= 0, got " + std::to_string(link_margin));
  if (!(tool_margin >= 0)) throw Error("collision.tool_margin: must be >= 0, got " + std::to_string(tool_margin));
  if (!(held_item_shrink >= 0 && held_item_shrink < 0.01)) {
    throw Error("collision.held_item_shrink: must be in [0, 0.01), got " + std::to_string(held_item_shrink));
  }
  if (!(held_item_margin >= 0)) {
    throw Error("collision.held_item_margin: must be >= 0, got " + std::to_string(held_item_margin));
  }
  if (self_collision_skip < 1) {
    throw Error("collision.self_collision_skip: must be >= 1, got " + std::to_string(self_collision_skip));
  }
}

struct CollisionWorld::Impl {
  const RobotCell* cell = nullptr;
  CollisionOptions options;
  robot::Data data;
  std::vector<RobotObject> robot;
  std::optional<RobotObject> held;
  Pose X_tip_item = Pose::Identity();
  std::deque<std::unique_ptr<fcl::CollisionObjectd>> boxes;
  std::deque<std::unique_ptr<ObjectInfo>> box_info;
  long queries = 0;
  int held_link = 0;  // link index given to a held item

  // The broad phase. The scene is small (tens of robot shapes, tens of boxes) and the world is
  // static between queries, so instead of FCL's dynamic AABB trees (whose per-query refit
  // dominated the cost) the candidate pairs are fixed lists, culled by inline AABB tests:
  // `moving` are the robot shapes that move (not on the fixed base link) plus a held item;
  // `self_pairs` the pairs of them checked for self-collision; boxes' AABBs are computed once.
  struct Moving {
    fcl::CollisionObjectd* object = nullptr;
    const ObjectInfo* info = nullptr;
    int link = 0;
  };
  std::vector<Moving> moving;
  std::vector<std::pair<int, int>> self_pairs;  // indices into `self_all`
  std::vector<fcl::AABBd> box_aabb;

  bool pair_checked(int a, int b) const {
    if (a < 0 && b < 0) return false;  // world vs world
    if (a < 0 || b < 0) return std::max(a, b) != 0;  // the base link is fixed to the world
    return std::abs(a - b) > options.self_collision_skip;
  }

  void rebuild_pairs() {
    moving.clear();
    for (const RobotObject& r : robot)
      if (r.link != 0) moving.push_back({r.object.get(), r.info.get(), r.link});
    if (held) moving.push_back({held->object.get(), held->info.get(), held->link});
    self_pairs.clear();
    // Self pairs between any robot shapes (the fixed base link's included: the arm can hit it).
    std::vector<Moving> all;
    for (const RobotObject& r : robot) all.push_back({r.object.get(), r.info.get(), r.link});
    if (held) all.push_back({held->object.get(), held->info.get(), held->link});
    self_all = all;
    for (int i = 0; i < static_cast<int>(all.size()); ++i)
      for (int j = i + 1; j < static_cast<int>(all.size()); ++j)
        if (pair_checked(all[i].link, all[j].link)) self_pairs.emplace_back(i, j);
  }
  std::vector<Moving> self_all;  // every robot shape (+ held item), indexed by self_pairs

  static bool overlap(const fcl::AABBd& a, const fcl::AABBd& b) {
    return a.min_.x() <= b.max_.x() && b.min_.x() <= a.max_.x() && a.min_.y() <= b.max_.y() &&
           b.min_.y() <= a.max_.y() && a.min_.z() <= b.max_.z() && b.min_.z() <= a.max_.z();
  }

  static bool narrow(const fcl::CollisionObjectd* o1, const fcl::CollisionObjectd* o2) {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    return fcl::collide(o1, o2, request, result) != 0;
  }

  // Whether any checked pair collides; with `cull` false every pair goes to the narrow phase
  // (the exhaustive reference of the tests).
  bool collide(std::string* what, bool cull) const {
    for (const auto& [i, j] : self_pairs) {
      const Moving& a = self_all[static_cast<std::size_t>(i)];
      const Moving& b = self_all[static_cast<std::size_t>(j)];
      if (cull && !overlap(a.object->getAABB(), b.object->getAABB())) continue;
      if (narrow(a.object, b.object)) {
        if (what) *what = a.info->name + " vs " + b.info->name;
        return true;
      }
    }
    for (const Moving& a : moving) {
      const fcl::AABBd& ab = a.object->getAABB();
      for (std::size_t k = 0; k < boxes.size(); ++k) {
        if (cull && !overlap(ab, box_aabb[k])) continue;
        if (narrow(a.object, boxes[k].get())) {
          if (what) *what = a.info->name + " vs " + box_info[k]->name;
          return true;
        }
      }
    }
    return false;
  }

  void pose_robot(const VecX& q) {
    const auto& model = cell->model;
    robot::forward_kinematics(model, data, q);
    const Pose& X_wb = cell->cell.X_world_base;
    int last_link = -1;
    Pose X_world_link = Pose::Identity();
    for (auto& r : robot) {
      if (r.link != last_link) {
        X_world_link = X_wb * data.X_base_link[r.link];
        last_link = r.link;
      }
      r.object->setTransform(X_world_link * r.X_link_shape);
      r.object->computeAABB();
    }
    if (held) {
      held->object->setTransform(X_wb * data.X_base_tip * held->X_link_shape);
      held->object->computeAABB();
    }
  }
};

CollisionWorld::CollisionWorld(const RobotCell& cell, const CollisionOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->cell = &cell;
  impl_->options = options;
  impl_->data = robot::make_data(cell.model);
  const int nlinks = static_cast<int>(cell.model.links.size());
  impl_->held_link = nlinks;  // one past the last link
  for (int l = 0; l < nlinks; ++l) {
    const auto& link = cell.model.links[l];
    for (std::size_t s = 0; s < link.shapes.size(); ++s) {
      const bool tool = link.shapes[s].from_tool;
      RobotObject r;
      r.link = l;
      r.shape = static_cast<int>(s);
      r.X_link_shape = link.shapes[s].X_link_shape;
      r.object = std::make_unique<fcl::CollisionObjectd>(
          make_geometry(link.shapes[s], tool ? options.tool_margin : options.link_margin));
      r.info = std::make_unique<ObjectInfo>(ObjectInfo{
          l, (tool ? "tool " : "link ") + link.name + (link.shapes[s].name.empty() ? "" : "/" + link.shapes[s].name)});
      r.object->setUserData(r.info.get());
      impl_->robot.push_back(std::move(r));
    }
  }
  impl_->rebuild_pairs();
  for (const BoxObstacle& b : cell.cell.obstacles) add_box(b);
}

CollisionWorld::~CollisionWorld() = default;

int CollisionWorld::add_box(const BoxObstacle& box) {
  if (!(box.size.minCoeff() > 0)) throw Error("obstacle '" + box.name + "': size must be > 0");
  auto obj = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(box.size), box.X_world_box);
  obj->computeAABB();
  impl_->box_info.push_back(std::make_unique<ObjectInfo>(ObjectInfo{-1, box.name}));
  obj->setUserData(impl_->box_info.back().get());
  impl_->box_aabb.push_back(obj->getAABB());
  impl_->boxes.push_back(std::move(obj));
  return static_cast<int>(impl_->boxes.size()) - 1;
}

void CollisionWorld::truncate_boxes(int count) {
  while (static_cast<int>(impl_->boxes.size()) > std::max(count, 0)) {
    impl_->boxes.pop_back();
    impl_->box_info.pop_back();
    impl_->box_aabb.pop_back();
  }
}

int CollisionWorld::box_count() const { return static_cast<int>(impl_->boxes.size()); }

void CollisionWorld::add_container(const Vec3& s, double t) {
  if (!(s.minCoeff() > 0)) throw Error("container.size: must be > 0");
  if (!(t > 0)) throw Error("container.wall_thickness: must be > 0, got " + std::to_string(t));
  const Pose& X = impl_->cell->cell.X_world_container;
  auto box = [&](const std::string& name, const Vec3& centre, const Vec3& size) {
    BoxObstacle b;
    b.name = name;
    b.X_world_box = X * Eigen::Translation3d(centre);
    b.size = size;
    add_box(b);
  };
  box("container floor", {s.x() / 2, s.y() / 2, -t / 2}, {s.x() + 2 * t, s.y() + 2 * t, t});
  box("container wall x-", {-t / 2, s.y() / 2, s.z() / 2}, {t, s.y() + 2 * t, s.z()});
  box("container wall x+", {s.x() + t / 2, s.y() / 2, s.z() / 2}, {t, s.y() + 2 * t, s.z()});
  box("container wall y-", {s.x() / 2, -t / 2, s.z() / 2}, {s.x(), t, s.z()});
  box("container wall y+", {s.x() / 2, s.y() + t / 2, s.z() / 2}, {s.x(), t, s.z()});
}

double CollisionWorld::set_cup_diameter(double diameter) {
  if (!(diameter > 0 && diameter <= 1.0)) throw Error("cup diameter: must be in (0, 1] m, got " + std::to_string(diameter));
  double before = 0;
  for (RobotObject& r : impl_->robot) {
    const robot::Shape& s = impl_->cell->model.links[r.link].shapes[r.shape];
    if (!s.from_tool || s.name != "cup" || s.kind != robot::Shape::Kind::Cylinder) continue;
    const auto* cyl = static_cast<const fcl::Cylinderd*>(r.object->collisionGeometry().get());
    before = 2.0 * (cyl->radius - impl_->options.tool_margin);
    r.object = std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Cylinderd>(0.5 * diameter + impl_->options.tool_margin, cyl->lz));
    r.object->setUserData(r.info.get());
  }
  impl_->rebuild_pairs();
  return before;
}

void CollisionWorld::set_held_item(const std::optional<HeldItem>& item, bool free_space) {
  impl_->held.reset();
  if (item) {
    const double pad = free_space ? impl_->options.held_item_margin : -impl_->options.held_item_shrink;
    const Vec3 size = item->size + Vec3::Constant(2 * pad);
    if (!(size.minCoeff() > 0)) throw Error("held item '" + item->name + "': size must be > 0");
    RobotObject r;
    r.link = impl_->held_link;
    r.X_link_shape = item->X_tip_item;
    r.object = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(size));
    r.info = std::make_unique<ObjectInfo>(ObjectInfo{impl_->held_link, "held item '" + item->name + "'"});
    r.object->setUserData(r.info.get());
    impl_->held = std::move(r);
  }
  impl_->rebuild_pairs();
}

bool CollisionWorld::in_collision(const VecX& q, std::string* what) {
  ++impl_->queries;
  impl_->pose_robot(q);
  return impl_->collide(what, true);
}

bool CollisionWorld::in_collision_exhaustive(const VecX& q, std::string* what) {
  impl_->pose_robot(q);
  return impl_->collide(what, false);
}

long CollisionWorld::queries() const { return impl_->queries; }

VecX CollisionWorld::travel_bound(double reach_extra) const {
  const auto& model = impl_->cell->model;
  const int n = model.nq();
  VecX r = VecX::Zero(n);
  double beyond = model.X_last_tip.translation().norm() + reach_extra;
  for (int k = n - 1; k >= 0; --k) {
    r(k) = beyond;
    beyond += model.joints[k].X_parent_joint.translation().norm();
  }
  return r;
}

}  // namespace robopack::motion
