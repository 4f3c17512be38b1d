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

/// The whole job on the library: plan, evaluate, motion, physics check, execution and report as
/// the options ask; the files those stages write in a `robopack pack` run folder.
JobOutcome run_job(const nlohmann::json& request, const JobContext& context);

}  // namespace robopack::serve
