#pragma once
/// @file
/// Internal: MuJoCo 2.2.2 glue. Error handler that throws, owning pointers, loading MJCF
/// text through MuJoCo's virtual file system.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

namespace robopack::sim::detail {

/// While alive, MuJoCo's error handler throws robopack::Error (instead of printing,
/// waiting for Enter and exiting the process) and its warnings are collected here instead
/// of printed. MuJoCo's handlers are process-wide function pointers: one scope at a time
/// per process (nested scopes on one thread are fine; the innermost collects warnings).
class MujocoScope {
 public:
  MujocoScope();
  ~MujocoScope();
  MujocoScope(const MujocoScope&) = delete;
  MujocoScope& operator=(const MujocoScope&) = delete;

  /// Warnings MuJoCo reported while this scope was innermost.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  void (*previous_error_)(const char*);
  void (*previous_warning_)(const char*);
  MujocoScope* previous_scope_;
  std::vector<std::string> warnings_;
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Compile MJCF text (through an in-memory VFS file; 2.2.2 has no mj_addBufferVFS).
/// Throws robopack::Error with MuJoCo's message on failure.
ModelPtr load_model(const std::string& mjcf);

/// Id of the MuJoCo object `name` of type `type`; throws if missing.
int object_id(const mjModel* m, mjtObj type, const std::string& name);

/// Addresses of one item of a scene (robopack/sim/scene.hpp: body `B`, free joint
/// `B_joint`, box geom `B_geom`) in mjModel/mjData.
struct ItemIds {
  int body = 0;
  int joint = 0;
  int qpos = 0;  ///< Free joint: 3 position + 4 quaternion.
  int dof = 0;   ///< Free joint: 3 linear (world) + 3 angular (body).
  int geom = 0;
};

/// Look up the item whose body is named `body`; throws if a part is missing.
ItemIds item_ids(const mjModel* m, const std::string& body);

/// The container's slide joints `container_x`, `container_y` of a scene.
struct ContainerIds {
  int body = 0;
  int qpos_x = 0, qpos_y = 0;
  int dof_x = 0, dof_y = 0;
};

/// Look up the container; throws if a part is missing.
ContainerIds container_ids(const mjModel* m);

/// Drive the container dynamically along a reference (position, velocity, acceleration in
/// the plane) for the next step: its joints get the force M (a + kp (x − q) + kv (v − q̇)),
/// kp = 2500 /s², kv = 100 /s (critically damped, 0.02 s), so that MuJoCo integrates it
/// consistently with the items on it. (Setting its position and velocity every step, a
/// kinematic "teleport", makes items touching a wall creep by about 9 mm per 1 m/s of
/// peak speed: an artefact, not physics.)
void drive_container(mjData* d, const ContainerIds& c, double mass, const double position[2], const double velocity[2],
                     const double acceleration[2]);

/// drop_phantom_contacts()' bound [m]: a contact is a phantom when it is deeper than this and
/// deeper by more than this than its two boxes overlap along its normal.
inline constexpr double kPhantomDepth = 0.005;

/// MuJoCo 2.2.2's box-box collider sometimes returns, beside the true contacts of two boxes
/// resting face to face with an edge of one nearly flush with the other's, a phantom contact
/// as deep as a box is wide (google-deepmind/mujoco#3476, still open in 3.11): the solver
/// throws the resting box off. (The 100-order study's order 43 with noise: a 292 mm snack bag
/// at rest on the 300 mm pick table got contacts 55 and 288 mm deep, was thrown 80 mm up and
/// landed 27 mm off.) Takes out of this step's contacts those between two boxes, one of them
/// on a free body (the items: no other body of these scenes has a free joint), that are
/// deeper than `depth` and deeper by more than `depth` than the two boxes overlap along the
/// contact's normal (a true contact, however fast the impact, is at most that overlap; the
/// phantoms there were 55-311 mm deep where the boxes overlapped 0.004 mm) and, when it took
/// any, makes the constraints again (mj_makeConstraint, mj_projectConstraint) and recomputes
/// the velocity stage (mj_fwdVelocity): call it between mj_step1() and mj_step2() (Euler
/// integrator). Returns how many it took out.
int drop_phantom_contacts(const mjModel* m, mjData* d, double depth = kPhantomDepth);

}  // namespace robopack::sim::detail
