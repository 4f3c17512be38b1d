#pragma once
/// @file
/// The jobs the service accepted, kept in one SQLite database (WAL journal, synchronous=FULL:
/// a job is on disk before its 202 goes out, and survives a crash of the process or the
/// machine). One connection, serialised by a mutex; every write is one transaction.

#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace robopack::serve {

/// A job's row. Times are ISO 8601 UTC ("2026-12-24T18:00:00.123Z"); empty when not reached.
struct JobRecord {
  std::string id;
  std::string state;     ///< queued | running | done | failed | cancelled
  std::string stage;     ///< The stage running or last run (e.g. "plan", "motion"); empty before.
  double progress = 0;   ///< Fraction of the stage done, 0..1.
  std::string status;    ///< done: the result's status (ok | partial | failed); else empty.
  std::string summary;   ///< done: the result's one-line summary.
  std::string error;     ///< failed or cancelled: why.
  std::string note;      ///< What the server did to it besides running it (re-queued after a restart).
  int attempts = 0;      ///< Times a worker started it.
  std::string created, started, finished;
};

class JobStore {
 public:
  /// Open (or create) the database at `path`. Throws robopack::Error naming the file.
  explicit JobStore(const std::filesystem::path& path);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  /// Add a queued job holding `request` (JSON text) in one BEGIN IMMEDIATE transaction, if fewer
  /// than `max_queued` jobs are queued; false (nothing written) if the queue is full.
  bool insert(const std::string& id, const std::string& request, int max_queued);

  std::optional<JobRecord> get(const std::string& id) const;
  /// The request a job was accepted with (JSON text); throws robopack::Error if there is no such job.
  std::string request(const std::string& id) const;

  /// queued -> running (attempts + 1); false if the job is not queued (cancelled meanwhile).
  bool start(const std::string& id);
  void set_progress(const std::string& id, const std::string& stage, double progress);
  /// running -> `state` (done | failed | cancelled) with the result's status and summary, or the error.
  void finish(const std::string& id, const std::string& state, const std::string& status,
              const std::string& summary, const std::string& error);
  /// queued -> cancelled; false if the job is not queued.
  bool cancel_queued(const std::string& id, const std::string& reason);
  /// running -> queued, with `note` (a server stop that interrupted it).
  void requeue(const std::string& id, const std::string& note);

  /// At start-up: every job left `running` by a server that stopped is queued again, or failed
  /// with the reason once it was started `max_attempts` times. Returns the queued jobs' ids,
  /// oldest first.
  std::vector<std::string> recover(int max_attempts);

  /// Jobs by state (every state present, 0 when none).
  std::map<std::string, long long> count_by_state() const;

 private:
  mutable std::mutex mutex_;
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

/// The current time as ISO 8601 UTC with milliseconds.
std::string utc_now();

}  // namespace robopack::serve
