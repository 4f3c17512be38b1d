#pragma once
/// @file
/// Triangle meshes of URDF `<mesh>` geometry: binary and ASCII STL, OBJ and COLLADA (DAE),
/// read with Assimp (Debian's libassimp-dev), and the resolution of a URDF mesh file name
/// (`package://NAME/...`, `file://...`, a plain path) to a file.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace robopack::robot {

/// A triangle mesh in its link's collision frame, the URDF `scale` applied [m].
struct Mesh {
  std::vector<Eigen::Vector3d> vertices;   ///< Distinct vertices.
  std::vector<Eigen::Vector3i> triangles;  ///< Indices into `vertices`, counter-clockwise seen from outside.
  std::string file;                        ///< The file it was read from.
};

/// Where the packages of `package://NAME/...` file names lie: NAME -> folder.
using PackageMap = std::map<std::string, std::filesystem::path>;

/// The file of a URDF mesh file name: `package://NAME/rest` -> map[NAME] / rest (the longest
/// NAME of the map that prefixes `NAME/rest` wins, so that a map entry may name a folder inside
/// a package, e.g. "example-robot-data/robots/ur_description"); `file:///abs` -> /abs;
/// `file://rel` and a plain relative path -> base_dir / rel. Throws robopack::Error when a
/// package is not in the map (the message names the package and the map's entries).
std::filesystem::path resolve_mesh_path(const std::string& filename, const PackageMap& packages,
                                        const std::filesystem::path& base_dir);

/// Read the triangles of every mesh of the scene in `path` (nodes' transforms applied, the
/// scene's unit scale as Assimp reports it), each vertex multiplied by `scale`, identical
/// vertices joined. Throws robopack::Error naming the file when it cannot be read or holds no
/// triangle.
std::shared_ptr<const Mesh> load_mesh(const std::filesystem::path& path, const Eigen::Vector3d& scale);

}  // namespace robopack::robot
