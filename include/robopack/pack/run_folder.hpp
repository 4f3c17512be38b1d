#pragma once
/// @file
/// The run folder of the whole job (`robopack pack -o DIR`, docs/formats.md): plan.json,
/// metrics.json, pack.json, order.json when the job chose a box, and for the stages that ran trajectories.json, verify.json with
/// pictures/, execute.json and report.html.
///
/// The folder is written whole or not at all: every file goes into a fresh temporary folder
/// beside DIR, which then takes DIR's place. An earlier run folder in DIR is replaced as a
/// whole (so a re-run never mixes runs); a DIR that holds anything else is refused, and a
/// run cut short leaves DIR as it was. pack.json lists the files of its run and says whether
/// the run was complete or interrupted, and the result's status.

#include "robopack/core/order.hpp"
#include "robopack/pack/options.hpp"
#include "robopack/pack/result.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace robopack::pack {

/// The order the run folder's files are of: `given` (the order given to pack::run), or
/// result.order when the job chose a box (result.box), which the folder then holds as order.json.
const Order& packed_order(const Order& given, const PackResult& result);

/// pack.json ("robopack.pack/1"): the run's status, stages and files, the options that shape
/// what the robot meets, and every screened candidate. `order_source` names the order (its
/// file), `files` the run folder's files.
nlohmann::json pack_json(const Order& order, const PackOptions& options, const PackResult& result,
                         const std::string& order_source, const std::vector<std::string>& files = {});

/// Write the run folder `dir` (see the file comment); `order_source` as for pack_json().
/// Returns the files written, relative to `dir`. Throws robopack::Error, writing nothing, if
/// `dir` exists and is neither empty nor a robopack run folder (one with a pack.json).
std::vector<std::string> write_run_folder(const std::filesystem::path& dir, const Order& order,
                                          const PackOptions& options, const PackResult& result,
                                          const std::string& order_source);

}  // namespace robopack::pack
