#pragma once
// Internal: the server's state, shared by server.cpp (life cycle, workers) and routes.cpp.

#include "robopack/serve/job_store.hpp"
#include "robopack/serve/metrics.hpp"
#include "robopack/serve/server.hpp"

#include "plan_pool.hpp"

#include <httplib.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace robopack::serve {

/// httplib's server with a listen backlog of SOMAXCONN instead of the library's 5 (a burst of
/// connections would otherwise wait for SYN retries).
class HttpServer : public httplib::Server {
 public:
  bool bind_with_backlog(const std::string& host, int port, int backlog);
  int bound_port() const { return port_; }

 private:
  int port_ = -1;
};

struct RunningJob {
  std::atomic<bool> cancel{false};
  std::atomic<bool> shutdown{false};  ///< Cancelled by stop(): queued again, not cancelled.
};

struct Server::Impl {
  explicit Impl(ServerOptions o) : options(std::move(o)) {}

  ServerOptions options;
  int workers = 1, plan_slots = 1;
  std::unique_ptr<JobStore> store;
  Metrics metrics;
  HttpServer http;
  PlanPool planners;  ///< Computes /v1/plan and /v1/evaluate.
  std::thread listener;

  // Jobs: the queue of ids waiting for a worker, the running ones.
  std::mutex jobs_mutex;
  std::condition_variable jobs_cv;
  std::deque<std::string> queue;
  std::map<std::string, std::shared_ptr<RunningJob>> running;
  std::vector<std::thread> pool;
  bool stop_workers = false;

  std::atomic<bool> started{false}, draining{false}, stopped{false};
  std::mutex stop_mutex;
  std::condition_variable stop_cv;

  std::filesystem::path job_folder(const std::string& id) const { return options.data / "jobs" / id; }

  void install_routes();     // routes.cpp: the three below
  void install_checks();
  void install_sync_routes();
  void install_job_routes();
  void worker_loop();        // server.cpp
  void run_one(const std::string& id);
  std::string new_job_id();
  /// Queue a job that is in the store as queued.
  void enqueue(const std::string& id);
};

}  // namespace robopack::serve
