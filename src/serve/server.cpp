#include "server_impl.hpp"

#include "robopack/core/error.hpp"

#include <sys/socket.h>

#include <chrono>
#include <random>

namespace robopack::serve {

bool HttpServer::bind_with_backlog(const std::string& host, int port, int backlog) {
  port_ = port == 0 ? bind_to_any_port(host) : (bind_to_port(host, port) ? port : -1);
  if (port_ < 0) return false;
  // listen() again on a listening socket only sets its backlog (Linux, POSIX).
  return ::listen(svr_sock_, backlog) == 0;
}

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

Server::~Server() {
  try {
    stop();
  } catch (...) {  // A destructor does not throw; stop() has logged nothing to lose.
  }
}

int Server::port() const { return impl_->http.bound_port(); }

void Server::start() {
  Impl& s = *impl_;
  if (s.started.exchange(true)) throw Error("serve: the server was started already");
  ServerOptions& o = s.options;
  if (!is_loopback(o.host) && o.token.empty())
    throw Error("serve: --bind " + o.host + " is not a loopback address: a bearer token is required (--token-file)");
  if (o.port < 0 || o.port > 65535) throw Error("serve: port " + std::to_string(o.port) + " is out of range");
  if (o.workers < 0) throw Error("serve: --workers must be >= 0");
  const int cores = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  s.workers = o.workers > 0 ? o.workers : std::max(1, cores - 1);
  s.plan_slots = o.plan_slots > 0 ? o.plan_slots : cores;
  if (!o.runner) o.runner = run_job;

  std::error_code ec;
  std::filesystem::create_directories(o.data / "jobs", ec);
  if (ec) throw Error("serve: " + (o.data / "jobs").string() + ": cannot create the data folder: " + ec.message());
  s.store = std::make_unique<JobStore>(o.data / "jobs.db");
  for (const std::string& id : s.store->recover(o.max_attempts)) s.queue.push_back(id);

  s.install_routes();
  s.http.new_task_queue = [n = o.http_threads] { return new httplib::ThreadPool(static_cast<std::size_t>(n)); };
  s.http.set_payload_max_length(o.max_body_bytes);
  s.http.set_read_timeout(o.read_timeout_s, 0);
  s.http.set_write_timeout(o.write_timeout_s, 0);
  s.http.set_keep_alive_timeout(o.keep_alive_s);
  s.http.set_keep_alive_max_count(1000);
  if (!s.http.bind_with_backlog(o.host, o.port, SOMAXCONN))
    throw Error("serve: cannot listen on " + o.host + ":" + std::to_string(o.port) + " (in use, or not an address here)");
  s.planners.start(s.plan_slots, o.max_waiting_plans);
  for (int k = 0; k < s.workers; ++k) s.pool.emplace_back([&s] { s.worker_loop(); });
  s.listener = std::thread([&s] { s.http.listen_after_bind(); });
  // httplib 0.11 has no wait_until_ready(): the listener runs once is_running() says so.
  while (!s.http.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void Server::stop() {
  Impl& s = *impl_;
  if (!s.started || s.draining.exchange(true)) {
    wait();
    return;
  }
  // 1. No new work: POSTs get 503 (routes.cpp reads `draining`); workers take no queued job.
  {
    const std::lock_guard<std::mutex> lock(s.jobs_mutex);
    s.stop_workers = true;
  }
  s.jobs_cv.notify_all();
  // 2. Running jobs may finish within the grace period; then they are cancelled (queued again).
  {
    std::unique_lock<std::mutex> lock(s.jobs_mutex);
    s.jobs_cv.wait_for(lock, std::chrono::duration<double>(s.options.grace_s), [&] { return s.running.empty(); });
    for (auto& [id, job] : s.running) {
      job->shutdown = true;
      job->cancel = true;
    }
  }
  for (std::thread& t : s.pool) t.join();
  s.pool.clear();
  // 3. Close the listener.
  s.http.stop();
  if (s.listener.joinable()) s.listener.join();
  s.planners.stop();  // after the connections: none can hand over a request any more
  {
    const std::lock_guard<std::mutex> lock(s.stop_mutex);
    s.stopped = true;
  }
  s.stop_cv.notify_all();
}

void Server::wait() {
  Impl& s = *impl_;
  if (!s.started) return;
  std::unique_lock<std::mutex> lock(s.stop_mutex);
  s.stop_cv.wait(lock, [&] { return s.stopped.load(); });
}

std::string Server::Impl::new_job_id() {
  static std::mutex mutex;
  static std::random_device device;
  const std::lock_guard<std::mutex> lock(mutex);
  static const char* hex = "0123456789abcdef";
  std::string id;
  for (int k = 0; k < 4; ++k) {
    std::uint32_t v = device();
    for (int b = 0; b < 8; ++b, v >>= 4) id += hex[v & 15U];
  }
  return id;
}

void Server::Impl::enqueue(const std::string& id) {
  {
    const std::lock_guard<std::mutex> lock(jobs_mutex);
    queue.push_back(id);
  }
  jobs_cv.notify_one();
}

void Server::Impl::worker_loop() {
  for (;;) {
    std::string id;
    {
      std::unique_lock<std::mutex> lock(jobs_mutex);
      jobs_cv.wait(lock, [&] { return stop_workers || !queue.empty(); });
      if (stop_workers) return;
      id = queue.front();
      queue.pop_front();
    }
    run_one(id);
  }
}

void Server::Impl::run_one(const std::string& id) {
  if (!store->start(id)) return;  // Cancelled while queued.
  auto job = std::make_shared<RunningJob>();
  {
    const std::lock_guard<std::mutex> lock(jobs_mutex);
    running[id] = job;
  }
  const auto t0 = std::chrono::steady_clock::now();
  bool timed_out = false;
  JobContext context;
  context.folder = job_folder(id);
  context.reach_cache = options.data / "reachability.bin";
  const std::filesystem::path partial = context.folder.string() + ".partial";
  std::string last_stage;
  double last_fraction = -1;
  context.progress = [&](const std::string& stage, double fraction) {
    if (stage == last_stage && fraction < last_fraction + 0.05 && fraction < 1) return;
    last_stage = stage;
    last_fraction = fraction;
    store->set_progress(id, stage, fraction);
  };
  context.cancelled = [&] {
    if (!timed_out && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > options.job_time_limit_s)
      timed_out = true;
    return timed_out || job->cancel.load();
  };
  std::string state = "done", status, summary, error;
  try {
    std::filesystem::remove_all(partial);
    std::filesystem::remove_all(context.folder);
    std::filesystem::create_directories(partial);
    JobContext in_partial = context;
    in_partial.folder = partial;
    const JobOutcome out = options.runner(nlohmann::json::parse(store->request(id)), in_partial);
    std::filesystem::rename(partial, context.folder);
    status = out.status;
    summary = out.summary;
  } catch (const JobCancelled&) {
    state = timed_out ? "failed" : "cancelled";
    error = timed_out ? "the job ran longer than the server's job time budget (" +
                            nlohmann::json(options.job_time_limit_s).dump() + " s)"
                      : "cancelled by DELETE /v1/jobs/" + id;
  } catch (const std::exception& e) {
    state = "failed";
    error = e.what();
  }
  std::error_code ec;
  std::filesystem::remove_all(partial, ec);
  if (job->shutdown && state == "cancelled") {
    store->requeue(id, "interrupted by a server stop at " + utc_now() + "; runs again at the next start");
  } else {
    store->finish(id, state, status, summary, error);
    metrics.job_finished(state);
  }
  {
    const std::lock_guard<std::mutex> lock(jobs_mutex);
    running.erase(id);
  }
  jobs_cv.notify_all();
}

}  // namespace robopack::serve
