#pragma once
/// @file
/// Where robopack's bundled data (robots, cells) is found at run time (docs/build.md). No path
/// is built into the binary: the folder is looked up each time it is asked for.

#include <filesystem>
#include <optional>

namespace robopack::io {

/// The bundled data folder (holds robots/ and cells/), or nothing when there is none:
///   1. $ROBOPACK_DATA_DIR when it is set and not empty (it must be a folder);
///   2. else the first `share/robopack/data` in the folder of the binary robopack runs in, or in
///      one of that folder's parents: an installed `P/bin/robopack` finds `P/share/robopack/data`,
///      a program or test in a build folder the build folder's `share/robopack/data` (a link to
///      the source tree's data/). "The binary" is the shared object holding robopack's code
///      (a Python module) when it was loaded from an absolute path, else the executable
///      (/proc/self/exe).
/// The path is made absolute with symbolic links resolved. Throws robopack::Error when
/// ROBOPACK_DATA_DIR names something that is not a folder.
std::optional<std::filesystem::path> find_data_dir();

/// find_data_dir(), or throws robopack::Error saying where it looked and how to fix it (set
/// ROBOPACK_DATA_DIR, or pass a cell file explicitly).
std::filesystem::path data_dir();

}  // namespace robopack::io
