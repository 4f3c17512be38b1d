// The HTTP routes of the service (docs/serve.md, schemas/openapi.json).
#include "server_impl.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/pack/boxes.hpp"

#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>

namespace robopack::serve {

namespace {

constexpr const char* kJson = "application/json";

/// The routes: a pattern, the template that names it in /metrics, and the methods it takes.
struct Route {
  std::regex pattern;
  std::string name;
  std::vector<std::string> methods;
};

const std::vector<Route>& routes() {
  static const std::vector<Route> table = {
      {std::regex("/healthz"), "/healthz", {"GET"}},
      {std::regex("/metrics"), "/metrics", {"GET"}},
      {std::regex("/v1/plan"), "/v1/plan", {"POST"}},
      {std::regex("/v1/evaluate"), "/v1/evaluate", {"POST"}},
      {std::regex("/v1/jobs"), "/v1/jobs", {"POST"}},
      {std::regex("/v1/jobs/[^/]+"), "/v1/jobs/{id}", {"GET", "DELETE"}},
      {std::regex("/v1/jobs/[^/]+/plan"), "/v1/jobs/{id}/plan", {"GET"}},
      {std::regex("/v1/jobs/[^/]+/trajectories"), "/v1/jobs/{id}/trajectories", {"GET"}},
      {std::regex("/v1/jobs/[^/]+/report"), "/v1/jobs/{id}/report", {"GET"}},
      {std::regex("/v1/jobs/[^/]+/pictures/[^/]+"), "/v1/jobs/{id}/pictures/{name}", {"GET"}},
      {std::regex("/v1/jobs/[^/]+/boxes/[^/]+/plan"), "/v1/jobs/{id}/boxes/{k}/plan", {"GET"}},
      {std::regex("/v1/jobs/[^/]+/boxes/[^/]+/trajectories"), "/v1/jobs/{id}/boxes/{k}/trajectories", {"GET"}},
      {std::regex("/v1/jobs/[^/]+/boxes/[^/]+/report"), "/v1/jobs/{id}/boxes/{k}/report", {"GET"}},
      {std::regex("/v1/jobs/[^/]+/boxes/[^/]+/pictures/[^/]+"), "/v1/jobs/{id}/boxes/{k}/pictures/{name}", {"GET"}},
  };
  return table;
}

const Route* find_route(const std::string& path) {
  for (const Route& r : routes())
    if (std::regex_match(path, r.pattern)) return &r;
  return nullptr;
}

// The time a request's handling began, per connection thread: set before routing, read by the logger.
thread_local std::chrono::steady_clock::time_point request_start{};

void send_error(httplib::Response& res, int code, const std::string& message, const std::string& path = "") {
  res.status = code;
  res.set_content(nlohmann::json{{"error", message}, {"path", path}}.dump() + "\n", kJson);
}

void send_json(httplib::Response& res, int code, const nlohmann::json& j) {
  res.status = code;
  res.set_content(j.dump() + "\n", kJson);
}

bool token_matches(const std::string& given, const std::string& token) {
  // Constant time in the token's length.
  unsigned diff = given.size() == token.size() ? 0U : 1U;
  for (std::size_t k = 0; k < token.size(); ++k)
    diff |= static_cast<unsigned>(static_cast<unsigned char>(k < given.size() ? given[k] : 0) ^
                                  static_cast<unsigned char>(token[k]));
  return diff == 0;
}

bool is_json_type(const std::string& content_type) {
  const std::string base = content_type.substr(0, content_type.find(';'));
  std::string t;
  for (char c : base)
    if (c != ' ') t += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return t == "application/json";
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The body's order and the plan options (body "options" merged over the query's), for /v1/plan.
struct PlanCall {
  Order order;
  pack::PlanOptions settings;
};

PlanCall read_plan_call(const httplib::Request& req, const RequestLimits& limits) {
  const nlohmann::json body = parse_body(req.body);
  std::multimap<std::string, std::string> query(req.params.begin(), req.params.end());
  nlohmann::json options = query_to_json(query);
  std::string where = "query";
  const bool wrapped = body.contains("order");
  if (wrapped) {
    for (auto it = body.begin(); it != body.end(); ++it)
      if (it.key() != "order" && it.key() != "options") throw BadRequest(400, it.key(), "unknown field (expected order, options)");
    if (body.contains("options")) {
      if (!body["options"].is_object()) throw BadRequest(400, "options", "must be an object");
      if (!options.empty()) throw BadRequest(400, "options", "give the options in the body or in the query, not both");
      options = body["options"];
      where = "options";
    }
  }
  PlanCall call;
  call.settings = read_plan_options(options, where, limits);
  call.order = read_order(wrapped ? body["order"] : body, wrapped ? "order" : "", limits);
  return call;
}

}  // namespace

nlohmann::json job_json(const JobRecord& r, const std::filesystem::path& folder);

void Server::Impl::install_routes() {
  install_checks();
  install_sync_routes();
  install_job_routes();
}

// Before routing: the token, the route and method, the content type and length, a stopping
// server; after the response: the metrics. Errors of httplib's own as JSON.
void Server::Impl::install_checks() {
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    request_start = std::chrono::steady_clock::now();
    const Route* route = find_route(req.path);
    if (!options.token.empty() && req.path != "/healthz") {
      const std::string auth = req.get_header_value("Authorization");
      if (auth.rfind("Bearer ", 0) != 0 || !token_matches(auth.substr(7), options.token)) {
        res.set_header("WWW-Authenticate", "Bearer");
        send_error(res, 401, auth.empty() ? "a bearer token is required (Authorization: Bearer ...)" : "wrong token");
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    if (!route) {
      send_error(res, 404, "no such route: " + req.path);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (std::find(route->methods.begin(), route->methods.end(), req.method) == route->methods.end()) {
      std::string allow;
      for (const std::string& m : route->methods) allow += (allow.empty() ? "" : ", ") + m;
      res.set_header("Allow", allow);
      send_error(res, 405, req.method + " is not allowed on " + route->name + " (allowed: " + allow + ")");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.method == "POST") {
      if (!is_json_type(req.get_header_value("Content-Type"))) {
        send_error(res, 415, "the body must be JSON (Content-Type: application/json), got '" +
                                 req.get_header_value("Content-Type") + "'");
        return httplib::Server::HandlerResponse::Handled;
      }
      if (req.has_header("Content-Length") &&
          std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10) > options.max_body_bytes) {
        send_error(res, 413, "the body is larger than this server's limit of " + std::to_string(options.max_body_bytes) +
                                 " bytes");
        res.set_header("Connection", "close");
        return httplib::Server::HandlerResponse::Handled;
      }
      if (draining) {
        res.set_header("Retry-After", "5");
        send_error(res, 503, "the server is stopping; try again after it restarts");
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });

  http.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    const Route* route = find_route(req.path);
    double latency = -1;
    if (request_start != std::chrono::steady_clock::time_point{})
      latency = std::chrono::duration<double>(std::chrono::steady_clock::now() - request_start).count();
    request_start = {};
    metrics.record(route ? route->name : "other", res.status, latency);
  });

  http.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    if (res.status == 413)
      send_error(res, 413, "the body is larger than this server's limit");
    else if (res.status == 404)
      send_error(res, 404, "no such route: " + req.path);
    else
      send_error(res, res.status, "HTTP " + std::to_string(res.status));
    return httplib::Server::HandlerResponse::Handled;
  }));

  http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    send_error(res, 500, "internal error: " + what);
  });
}

void Server::Impl::install_sync_routes() {
  // Runs `compute` on a planning thread: 429 when too many wait, 503 when none is free in time,
  // 400/413 for bad requests.
  auto in_slot = [this](httplib::Response& res, const std::function<void()>& compute) {
    const PlanPool::Got got = planners.run(options.plan_wait_s, [&] {
      try {
        compute();
      } catch (const BadRequest& e) {
        send_error(res, e.code(), e.what(), e.path());
      } catch (const Error& e) {
        send_error(res, 400, e.what());
      }
    });
    if (got != PlanPool::Got::done) {
      res.set_header("Retry-After", "1");
      if (got == PlanPool::Got::too_many_waiting)
        send_error(res, 429, "too many requests are waiting to be planned; try again shortly");
      else
        send_error(res, 503, "no planning slot was free within " + nlohmann::json(options.plan_wait_s).dump() + " s");
    }
  };

  http.Get("/healthz", [this](const httplib::Request&, httplib::Response& res) {
    std::size_t queued = 0, busy = 0;
    {
      const std::lock_guard<std::mutex> lock(jobs_mutex);
      queued = queue.size();
      busy = running.size();
    }
    send_json(res, draining ? 503 : 200,
              {{"status", draining ? "stopping" : "ok"}, {"workers", workers}, {"jobs_queued", queued},
               {"jobs_running", busy}});
  });

  http.Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    const std::string text = metrics.text([this] {
      std::vector<Metrics::Gauge> g;
      Metrics::Gauge depth{"robopack_job_queue_depth", "Jobs waiting for a worker.", {}};
      Metrics::Gauge busy{"robopack_jobs_running", "Jobs a worker is running.", {}};
      {
        const std::lock_guard<std::mutex> lock(jobs_mutex);
        depth.values[""] = static_cast<double>(queue.size());
        busy.values[""] = static_cast<double>(running.size());
      }
      Metrics::Gauge states{"robopack_jobs", "Jobs in the store, by state.", {}};
      for (const auto& [state, n] : store->count_by_state()) states.values["state=\"" + state + "\""] = static_cast<double>(n);
      Metrics::Gauge plans{"robopack_plan_slots_in_use", "Synchronous plan/evaluate requests computing.", {}};
      plans.values[""] = planners.busy();
      Metrics::Gauge waiting{"robopack_plan_requests_waiting", "Synchronous requests waiting for a slot.", {}};
      waiting.values[""] = planners.waiting();
      g = {depth, busy, states, plans, waiting};
      return g;
    });
    res.set_content(text, "text/plain; version=0.0.4; charset=utf-8");
  });

  http.Post("/v1/plan", [this, in_slot](const httplib::Request& req, httplib::Response& res) {
    in_slot(res, [&] {
      const PlanCall call = read_plan_call(req, options.limits);
      send_json(res, 200, plan_json(call.order, call.settings));
    });
  });

  http.Post("/v1/evaluate", [this, in_slot](const httplib::Request& req, httplib::Response& res) {
    in_slot(res, [&] {
      const nlohmann::json body = parse_body(req.body);
      for (auto it = body.begin(); it != body.end(); ++it)
        if (it.key() != "order" && it.key() != "plan") throw BadRequest(400, it.key(), "unknown field (expected order, plan)");
      if (!body.contains("order")) throw BadRequest(400, "order", "missing (required)");
      if (!body.contains("plan")) throw BadRequest(400, "plan", "missing (required)");
      const Order order = read_order(body["order"], "order", options.limits);
      Plan plan;
      try {
        plan = io::parse_plan(body["plan"], order, "plan");
      } catch (const Error& e) {
        throw bad_request_from(e, "plan", "plan");
      }
      send_json(res, 200, evaluate_json(order, plan));
    });
  });
}

void Server::Impl::install_job_routes() {
  http.Post("/v1/jobs", [this](const httplib::Request& req, httplib::Response& res) {
    try {
      const nlohmann::json body = parse_body(req.body);
      for (auto it = body.begin(); it != body.end(); ++it)
        if (it.key() != "order" && it.key() != "options") throw BadRequest(400, it.key(), "unknown field (expected order, options)");
      if (!body.contains("order")) throw BadRequest(400, "order", "missing (required)");
      (void)read_order(body["order"], "order", options.limits);
      (void)read_pack_options(body.value("options", nlohmann::json::object()), "options", options.limits);
      const std::string id = new_job_id();
      if (!store->insert(id, body.dump(), options.max_queued_jobs)) {
        res.set_header("Retry-After", "10");
        send_error(res, 503, "the job queue is full (" + std::to_string(options.max_queued_jobs) + " jobs waiting)");
        return;
      }
      enqueue(id);
      res.set_header("Location", "/v1/jobs/" + id);
      send_json(res, 202, job_json(*store->get(id), job_folder(id)));
    } catch (const BadRequest& e) {
      send_error(res, e.code(), e.what(), e.path());
    }
  });

  // The job of a request's {id}, or a 404 sent.
  auto find_job = [this](const httplib::Request& req, httplib::Response& res) -> std::optional<JobRecord> {
    const std::string id = req.matches[1];
    std::optional<JobRecord> r = store->get(id);
    if (!r) send_error(res, 404, "no job " + id, "id");
    return r;
  };

  http.Get(R"(/v1/jobs/([^/]+))", [this, find_job](const httplib::Request& req, httplib::Response& res) {
    if (const auto r = find_job(req, res)) send_json(res, 200, job_json(*r, job_folder(r->id)));
  });

  http.Delete(R"(/v1/jobs/([^/]+))", [this, find_job](const httplib::Request& req, httplib::Response& res) {
    const auto r = find_job(req, res);
    if (!r) return;
    if (store->cancel_queued(r->id, "cancelled by DELETE /v1/jobs/" + r->id + " before it ran")) {
      send_json(res, 200, job_json(*store->get(r->id), job_folder(r->id)));
      return;
    }
    {
      const std::lock_guard<std::mutex> lock(jobs_mutex);
      if (auto it = running.find(r->id); it != running.end()) {
        it->second->cancel = true;
        nlohmann::json j = job_json(*store->get(r->id), job_folder(r->id));
        j["cancel_requested"] = true;
        send_json(res, 202, j);
        return;
      }
    }
    const JobRecord now = *store->get(r->id);
    send_error(res, 409, "job " + r->id + " is " + now.state + "; only a queued or running job can be cancelled", "id");
  });

  // A result file of a done job; of box K's folder when the route has a box (a split job).
  auto result_route = [this, find_job](const std::string& file, const std::string& what, const std::string& type,
                                       bool of_box) {
    return [this, find_job, file, what, type, of_box](const httplib::Request& req, httplib::Response& res) {
      const auto r = find_job(req, res);
      if (!r) return;
      if (r->state != "done") {
        send_error(res, 409, "job " + r->id + " is " + r->state + "; its " + what + " is there once it is done", "id");
        return;
      }
      const std::filesystem::path folder = job_folder(r->id);
      const std::filesystem::path dir = of_box ? folder / ("box-" + std::string(req.matches[2])) : folder;
      if (of_box && !std::filesystem::is_directory(dir)) {
        send_error(res, 404, "job " + r->id + " has no box " + std::string(req.matches[2]), "box");
        return;
      }
      if (!of_box && std::filesystem::is_directory(folder / "box-1")) {
        send_error(res, 404, "job " + r->id + " was shared out over several boxes: GET " + std::string(req.path.substr(0, req.path.rfind('/'))) +
                                 "/boxes/K/" + what + " (its results list them)", "id");
        return;
      }
      const std::filesystem::path p = dir / file;
      if (!std::filesystem::exists(p)) {
        send_error(res, 404, "job " + r->id + " has no " + what + " (its options left that stage out)", "id");
        return;
      }
      res.set_content(read_file(p), type.c_str());
    };
  };
  const std::pair<const char*, const char*> results[] = {
      {"plan", "plan.json"}, {"trajectories", "trajectories.json"}, {"report", "report.html"}};
  for (const auto& [what, file] : results) {
    const char* type = std::string(file).ends_with(".html") ? "text/html; charset=utf-8" : kJson;
    http.Get(std::string(R"(/v1/jobs/([^/]+)/)") + what, result_route(file, what, type, false));
    http.Get(std::string(R"(/v1/jobs/([^/]+)/boxes/([1-9][0-9]?)/)") + what, result_route(file, what, type, true));
  }
  // The report's pictures (it links them as pictures/NAME.png, next to itself).
  const auto picture_route = [this, find_job](bool of_box) {
    return [this, find_job, of_box](const httplib::Request& req, httplib::Response& res) {
      const auto r = find_job(req, res);
      if (!r) return;
      const std::string name = req.matches[of_box ? 3 : 2];
      const std::filesystem::path dir =
          of_box ? job_folder(r->id) / ("box-" + std::string(req.matches[2])) : job_folder(r->id);
      const std::filesystem::path p = dir / "pictures" / name;
      if (r->state != "done" || !std::filesystem::exists(p)) {
        send_error(res, 404, "job " + r->id + " has no picture " + name, "name");
        return;
      }
      res.set_content(read_file(p), "image/png");
    };
  };
  http.Get(R"(/v1/jobs/([^/]+)/pictures/([A-Za-z0-9_-]+\.png))", picture_route(false));
  http.Get(R"(/v1/jobs/([^/]+)/boxes/([1-9][0-9]?)/pictures/([A-Za-z0-9_-]+\.png))", picture_route(true));
}

nlohmann::json job_json(const JobRecord& r, const std::filesystem::path& folder) {
  const std::string url = "/v1/jobs/" + r.id;
  auto or_null = [](const std::string& s) { return s.empty() ? nlohmann::json(nullptr) : nlohmann::json(s); };
  nlohmann::json j = {{"id", r.id},
                      {"url", url},
                      {"state", r.state},
                      {"stage", or_null(r.stage)},
                      {"progress", r.progress},
                      {"status", or_null(r.status)},
                      {"summary", or_null(r.summary)},
                      {"error", or_null(r.error)},
                      {"note", or_null(r.note)},
                      {"attempts", r.attempts},
                      {"created", r.created},
                      {"started", or_null(r.started)},
                      {"finished", or_null(r.finished)}};
  nlohmann::json results = nlohmann::json::object();
  if (r.state == "done") {
    const std::pair<const char*, const char*> files[] = {
        {"plan", "plan.json"}, {"trajectories", "trajectories.json"}, {"report", "report.html"}};
    const auto list = [&](const std::filesystem::path& dir, const std::string& base) {
      nlohmann::json l = nlohmann::json::object();
      for (const auto& [name, file] : files)
        if (std::filesystem::exists(dir / file)) l[name] = base + "/" + name;
      return l;
    };
    if (std::filesystem::is_directory(folder / "box-1")) {  // a split job: per box
      results["boxes"] = nlohmann::json::array();
      for (std::size_t k = 0; std::filesystem::is_directory(folder / pack::box_folder(k)); ++k)
        results["boxes"].push_back(list(folder / pack::box_folder(k), url + "/boxes/" + std::to_string(k + 1)));
    } else {
      results = list(folder, url);
    }
  }
  j["results"] = results;
  return j;
}

}  // namespace robopack::serve
