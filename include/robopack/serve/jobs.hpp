#pragma once
/// @file
/// What a job worker runs: one accepted request ({"order": ..., "options": ...}), its result
/// files written into a folder.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace robopack::serve {

/// What the worker gives a running job.
struct JobContext {
  std::filesystem::path folder;  ///< An empty folder for the result files (plan.json, report.html, ...).
  std::function<void(const std::string& stage, double fraction)> progress;  ///< Stage and its fraction done.
  std::function<bool()> cancelled;  ///< True once the job is to stop (DELETE, shutdown, time budget).
  std::filesystem::path reach_cache;  ///< The reachability map's cache file (shared by the jobs); empty: the library's.
};

/// The end of a job that ran: the result's status (ok | partial | failed) and its one-line summary.
struct JobOutcome {
  std::string status, summary;
};

/// Thrown by a job that saw JobContext::cancelled() (the worker says why).
class JobCancelled : public std::runtime_error {
 public:
  JobCancelled() : std::runtime_error("cancelled") {}
};

/// Runs one job; throws JobCancelled when cancelled, anything else when it failed.
using JobRunner = std::function<JobOutcome(const nlohmann::json& request, const JobContext& context)>;

/// The whole job on the library (pack::run: arrange, motion, verify, execute, report as the
/// options ask), its run folder written as `robopack pack -o` writes it (pack::write_run_folder),
/// with the order beside it as order.json. Progress: the stage that starts and the fraction of
/// the job's stages before it.
JobOutcome run_job(const nlohmann::json& request, const JobContext& context);

}  // namespace robopack::serve
