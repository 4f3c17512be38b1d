#pragma once
/// @file
/// The run folder of the whole job (`robopack pack -o DIR`, docs/formats.md): order.json (the
/// order the plan is of), plan.json, metrics.json, pack.json, and for the stages that ran trajectories.json, verify.json with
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

/// The order the run folder's files are of, which it holds as order.json: result.order (set by
/// pack::run: the order as given, in the chosen box if boxes were offered, or one box's share of
/// a split), or `given` when result.order is empty.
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
