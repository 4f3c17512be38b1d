#include "mujoco_support.hpp"

#include "robopack/core/error.hpp"

#include <cmath>
#include <cstring>

namespace robopack::sim::detail {

namespace {

// The innermost live scope on this thread (where warnings go).
thread_local MujocoScope* t_scope = nullptr;
thread_local std::vector<std::string>* t_warnings = nullptr;

[[noreturn]] void throw_error(const char* message) { throw Error(std::string("MuJoCo: ") + message); }

void collect_warning(const char* message) {
  if (t_warnings != nullptr) t_warnings->emplace_back(message);
}

}  // namespace

MujocoScope::MujocoScope()
    : previous_error_(mju_user_error), previous_warning_(mju_user_warning), previous_scope_(t_scope) {
  mju_user_error = &throw_error;
  mju_user_warning = &collect_warning;
  t_scope = this;
  t_warnings = &warnings_;
}

MujocoScope::~MujocoScope() {
  mju_user_error = previous_error_;
  mju_user_warning = previous_warning_;
  t_scope = previous_scope_;
  t_warnings = previous_scope_ != nullptr ? &previous_scope_->warnings_ : nullptr;
}

ModelPtr load_model(const std::string& mjcf) {
  // mjVFS is about 2 MB: on the heap.
  struct VfsDeleter {
    void operator()(mjVFS* v) const {
      mj_deleteVFS(v);
      delete v;
    }
  };
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const char* name = "robopack_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(mjcf.size())) != 0)
    throw Error("MuJoCo: cannot create the in-memory model file");
  const int index = mj_findFileVFS(vfs.get(), name);
  if (index < 0) throw Error("MuJoCo: in-memory model file not found");
  std::memcpy(vfs->filedata[index], mjcf.data(), mjcf.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  if (m == nullptr) throw Error(std::string("MuJoCo: cannot compile the model: ") + error);
  return ModelPtr(m);
}

int object_id(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw Error("MuJoCo model: no object named '" + name + "'");
  return id;
}

ItemIds item_ids(const mjModel* m, const std::string& body) {
  ItemIds s;
  s.body = object_id(m, mjOBJ_BODY, body);
  s.joint = object_id(m, mjOBJ_JOINT, body + "_joint");
  s.qpos = m->jnt_qposadr[s.joint];
  s.dof = m->jnt_dofadr[s.joint];
  s.geom = object_id(m, mjOBJ_GEOM, body + "_geom");
  return s;
}

ContainerIds container_ids(const mjModel* m) {
  ContainerIds c;
  c.body = object_id(m, mjOBJ_BODY, "container");
  const int jx = object_id(m, mjOBJ_JOINT, "container_x");
  const int jy = object_id(m, mjOBJ_JOINT, "container_y");
  c.qpos_x = m->jnt_qposadr[jx];
  c.qpos_y = m->jnt_qposadr[jy];
  c.dof_x = m->jnt_dofadr[jx];
  c.dof_y = m->jnt_dofadr[jy];
  return c;
}

void drive_container(mjData* d, const ContainerIds& c, double mass, const double position[2], const double velocity[2],
                     const double acceleration[2]) {
  const double kp = 2500.0, kv = 100.0;  // [1/s^2], [1/s]
  d->qfrc_applied[c.dof_x] =
      mass * (acceleration[0] + kp * (position[0] - d->qpos[c.qpos_x]) + kv * (velocity[0] - d->qvel[c.dof_x]));
  d->qfrc_applied[c.dof_y] =
      mass * (acceleration[1] + kp * (position[1] - d->qpos[c.qpos_y]) + kv * (velocity[1] - d->qvel[c.dof_y]));
}

namespace {

/// How far boxes g1 and g2 overlap along the unit vector n (the separating-axis projection:
/// the sum of their half extents along n less the distance of their centres along n) [m].
double box_overlap_along(const mjModel* m, const mjData* d, int g1, int g2, const mjtNum n[3]) {
  double reach = 0.0;
  for (int g : {g1, g2}) {
    const mjtNum* R = d->geom_xmat + 9 * g;  // row-major: column a is the box's axis a
    for (int a = 0; a < 3; ++a)
      reach += m->geom_size[3 * g + a] * std::abs(n[0] * R[a] + n[1] * R[3 + a] + n[2] * R[6 + a]);
  }
  const mjtNum* c1 = d->geom_xpos + 3 * g1;
  const mjtNum* c2 = d->geom_xpos + 3 * g2;
  return reach - std::abs(n[0] * (c2[0] - c1[0]) + n[1] * (c2[1] - c1[1]) + n[2] * (c2[2] - c1[2]));
}

/// Whether geom g belongs to a body with a free joint.
bool on_free_body(const mjModel* m, int g) {
  const int b = m->geom_bodyid[g];
  return m->body_jntnum[b] > 0 && m->jnt_type[m->body_jntadr[b]] == mjJNT_FREE;
}

}  // namespace

int drop_phantom_contacts(const mjModel* m, mjData* d, double depth) {
  int kept = 0, dropped = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    // A phantom: deeper than `depth`, between two boxes (one of them on a free body, an
    // item's), and deeper than the boxes overlap along the contact's own normal by more than
    // `depth` (a true contact, an impact at 5 m/s 11 mm deep in one step included, is at most
    // that overlap).
    const bool phantom = c.dist < -depth && (on_free_body(m, c.geom1) || on_free_body(m, c.geom2)) &&
                         m->geom_type[c.geom1] == mjGEOM_BOX && m->geom_type[c.geom2] == mjGEOM_BOX &&
                         -c.dist > box_overlap_along(m, d, c.geom1, c.geom2, c.frame) + depth;
    if (phantom) {
      ++dropped;
      continue;
    }
    if (kept != i) d->contact[kept] = c;
    ++kept;
  }
  if (dropped == 0) return 0;
  d->ncon = kept;
  mj_makeConstraint(m, d);
  mj_projectConstraint(m, d);
  mj_fwdVelocity(m, d);
  return dropped;
}

}  // namespace robopack::sim::detail
