#pragma once
/// @file
/// `robopack serve`: the packing service over HTTP (docs/serve.md, schemas/openapi.json).
/// Synchronous /v1/plan and /v1/evaluate; whole jobs queued (/v1/jobs), kept in SQLite under
/// the data folder and run by a bounded pool of workers; /healthz and /metrics. A Server is
/// started in-process on a port (0: any free one) and stopped by stop() or its destructor.

#include "robopack/serve/jobs.hpp"
#include "robopack/serve/requests.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace robopack::serve {

struct ServerOptions {
  std::string host = "127.0.0.1";  ///< Address to bind; not a loopback one needs `token`.
  int port = 8080;                 ///< 0: any free port (port() tells which).
  std::filesystem::path data = "robopack-data";  ///< jobs.db and jobs/<id>/ (created).
  int workers = 0;                 ///< Job workers; 0: cores - 1, at least 1.
  std::string token;               ///< Bearer token every route but /healthz needs; empty: none.
  std::size_t max_body_bytes = 4u << 20;  ///< Larger bodies: 413.
  RequestLimits limits;            ///< Items per order, planning budget.
  int max_queued_jobs = 1000;      ///< Queued jobs beyond which POST /v1/jobs gets 503 + Retry-After.
  int plan_slots = 0;              ///< /v1/plan and /v1/evaluate computed at once; 0: cores.
  int max_waiting_plans = 256;     ///< Requests waiting for a slot beyond which: 429 + Retry-After.
  double plan_wait_s = 30;         ///< Longest wait for a slot before 503 + Retry-After [s].
  double job_time_limit_s = 600;   ///< A job running longer is cancelled and fails with the reason.
  int max_attempts = 2;            ///< Starts of a job the server stopped during, before it fails.
  int http_threads = 64;           ///< Connections served at once (the others wait to be accepted).
  int read_timeout_s = 10, write_timeout_s = 10, keep_alive_s = 5;  ///< Per connection.
  double grace_s = 20;             ///< stop(): how long running jobs may finish before they are cancelled.
  JobRunner runner;                ///< Empty: run_job (tests put their own).
};

class Server {
 public:
  explicit Server(ServerOptions options);
  ~Server();  ///< stop() if running.
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Open the job store (re-queueing what a stopped server left running), start the workers,
  /// bind and serve in a thread. Throws robopack::Error (bad options, port taken, data folder).
  void start();
  int port() const;
  /// Stop accepting work (POSTs get 503), let running jobs finish for up to grace_s, cancel the
  /// rest (queued again, for the next start), then close the listener. Idempotent.
  void stop();
  /// Block until stop() has finished (from another thread or a signal).
  void wait();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// True for 127.0.0.0/8, ::1 and "localhost".
bool is_loopback(const std::string& host);

}  // namespace robopack::serve
