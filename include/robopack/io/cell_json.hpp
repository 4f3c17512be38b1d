#pragma once
/// @file
/// The cell format (JSON, "robopack.cell/1", see docs/motion.md): lengths in m, angles in
/// degrees at the I/O edge. Relative URDF paths are resolved against the cell file's folder.

#include "robopack/motion/cell.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace robopack::io {

/// Parse and validate a cell; relative paths are resolved against `base_dir`. Throws
/// robopack::Error "<source>: <json path>: <what is wrong>".
motion::Cell parse_cell(const nlohmann::json& j, const std::filesystem::path& base_dir,
                        const std::string& source = "cell");

/// Read, parse and validate a cell file.
motion::Cell read_cell_file(const std::filesystem::path& path);

/// The bundled default cell: `cells/default.json` in io::data_dir() (robopack/io/data_dir.hpp).
/// Throws robopack::Error, saying how to fix it, when the data folder is not found.
std::filesystem::path default_cell_path();

}  // namespace robopack::io
