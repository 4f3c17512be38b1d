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

}  // namespace robopack::sim::detail
