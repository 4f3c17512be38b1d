#include "mujoco_support.hpp"

#include "robopack/core/error.hpp"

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

}  // namespace robopack::sim::detail
