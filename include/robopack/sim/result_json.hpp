#pragma once
/// @file
/// The physics check's and the execution's results as JSON (verify.json, execute.json and the
/// `--json` output of `robopack verify` and `robopack execute`; docs/formats.md), SI units,
/// each with its `status` (core/status.hpp), and the pictures written as PNG files.

#include "robopack/core/order.hpp"
#include "robopack/core/status.hpp"
#include "robopack/sim/execute.hpp"
#include "robopack/sim/verify.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace robopack::sim {

/// The physics check's status: failed when the simulation failed or checked no item; ok when
/// every checked item ends within tolerance and the packing is stable; else partial.
Status status_of(const VerifyResult& result);

/// The execution's status: failed when the simulation failed or placed no item within
/// tolerance (or had none to place); ok when every packed item was placed within tolerance;
/// else partial. Contacts and picks tried again are reported, not part of the status.
Status status_of(const ExecutionResult& result);

/// Monte Carlo's status: ok when every item of every run was placed within tolerance, failed
/// when none was, else partial.
Status status_of(const MonteCarloResult& result);

/// verify.json: the counts, the verdict, the options the check ran with, the pictures' paths
/// and every item's errors.
nlohmann::json verify_to_json(const VerifyResult& result, const VerifyOptions& options,
                              const std::vector<std::string>& pictures = {});

/// execute.json: the counts, every item's pick, carry, descent and placement, the contacts,
/// the noise options and the pictures' paths.
nlohmann::json execution_to_json(const ExecutionResult& result, const ExecuteOptions& options,
                                 const std::vector<std::string>& pictures = {});

/// Monte Carlo over noise seeds: the share placed ok, per item its success rate.
nlohmann::json monte_carlo_to_json(const Order& order, const MonteCarloResult& result, const ExecuteOptions& options);

/// Write `images` as DIR/NAME.png (the folder created); returns the paths written.
std::vector<std::string> write_pictures(const std::filesystem::path& dir, const std::vector<Image>& images);

}  // namespace robopack::sim
