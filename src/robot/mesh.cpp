#include "robopack/robot/mesh.hpp"

#include "robopack/core/error.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <functional>

namespace robopack::robot {

std::filesystem::path resolve_mesh_path(const std::string& filename, const PackageMap& packages,
                                        const std::filesystem::path& base_dir) {
  const std::string pkg = "package://", file = "file://";
  if (filename.rfind(pkg, 0) == 0) {
    const std::string rest = filename.substr(pkg.size());
    const PackageMap::value_type* best = nullptr;
    for (const auto& entry : packages) {
      const std::string& name = entry.first;
      if (rest.size() > name.size() && rest.compare(0, name.size(), name) == 0 && rest[name.size()] == '/' &&
          (!best || name.size() > best->first.size())) {
        best = &entry;
      }
    }
    if (!best) {
      std::string known;
      for (const auto& [name, dir] : packages) known += (known.empty() ? "" : ", ") + name;
      const std::string package = rest.substr(0, rest.find('/'));
      throw Error("mesh '" + filename + "': package '" + package + "' is not in the cell's robot.packages" +
                  (known.empty() ? " (empty)" : " (" + known + ")"));
    }
    return best->second / rest.substr(best->first.size() + 1);
  }
  std::filesystem::path p(filename.rfind(file, 0) == 0 ? filename.substr(file.size()) : filename);
  return p.is_absolute() ? p : base_dir / p;
}

std::shared_ptr<const Mesh> load_mesh(const std::filesystem::path& path, const Eigen::Vector3d& scale) {
  if (!std::filesystem::is_regular_file(path)) throw Error("mesh file '" + path.string() + "' does not exist");
  Assimp::Importer importer;
  // COLLADA files say which axis is up; a URDF's mesh is in its link's frame as written.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) {
    throw Error("mesh file '" + path.string() + "': cannot be read: " + importer.GetErrorString());
  }
  auto mesh = std::make_shared<Mesh>();
  mesh->file = path.string();
  // Walk the node tree so that every mesh instance gets its node's transform.
  std::function<void(const aiNode*, const aiMatrix4x4&)> walk = [&](const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 T = parent * node->mTransformation;
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      const aiMesh* am = scene->mMeshes[node->mMeshes[m]];
      const int offset = static_cast<int>(mesh->vertices.size());
      for (unsigned v = 0; v < am->mNumVertices; ++v) {
        const aiVector3D p = T * am->mVertices[v];
        mesh->vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
      }
      for (unsigned f = 0; f < am->mNumFaces; ++f) {
        const aiFace& face = am->mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines
        mesh->triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                     offset + static_cast<int>(face.mIndices[1]),
                                     offset + static_cast<int>(face.mIndices[2]));
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], T);
  };
  walk(scene->mRootNode, aiMatrix4x4());
  if (mesh->triangles.empty()) throw Error("mesh file '" + path.string() + "': holds no triangle");
  return mesh;
}

}  // namespace robopack::robot
