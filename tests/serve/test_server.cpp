// The service in-process: started on a free loopback port in a temporary data folder, driven
// with cpp-httplib's client, stopped at the end of each test.
#include "robopack/serve/job_store.hpp"
#include "robopack/serve/server.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

namespace robopack::serve {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string order_text(const std::string& name = "sim-1-same-rigid.json") {
  return io::read_text_file(std::string(ROBOPACK_SOURCE_DIR) + "/examples/paper/" + name);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(ROBOPACK_BINARY_DIR) / "tests" / "serve" / ("data_" + name);
  fs::remove_all(d);
  return d;
}

/// A runner that blocks until cancelled (or `release` is set), then finishes.
struct BlockingRunner {
  std::shared_ptr<std::atomic<bool>> release = std::make_shared<std::atomic<bool>>(false);
  JobRunner runner() const {
    auto r = release;
    return [r](const json&, const JobContext& c) {
      c.progress("hold", 0.5);
      while (!r->load()) {
        if (c.cancelled()) throw JobCancelled();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      return JobOutcome{"ok", "released"};
    };
  }
};

class ServeTest : public ::testing::Test {
 protected:
  ServerOptions options(const std::string& name) {
    ServerOptions o;
    o.port = 0;
    o.data = fresh_dir(name);
    o.workers = 1;
    o.max_body_bytes = 256 * 1024;
    o.limits.max_items = 40;
    o.grace_s = 0.2;
    return o;
  }
  void start(ServerOptions o) {
    server = std::make_unique<Server>(std::move(o));
    server->start();
    client = std::make_unique<httplib::Client>("127.0.0.1", server->port());
    client->set_read_timeout(60, 0);
  }
  void TearDown() override {
    if (server) server->stop();
  }
  httplib::Result post(const std::string& path, const std::string& body, const std::string& type = "application/json") {
    return client->Post(path.c_str(), body, type.c_str());
  }
  /// GET /v1/jobs/ID until its state is one of `states` (at most 60 s).
  json wait_for(const std::string& id, const std::vector<std::string>& states) {
    for (int k = 0; k < 6000; ++k) {
      auto r = client->Get(("/v1/jobs/" + id).c_str());
      if (r && r->status == 200) {
        const json j = json::parse(r->body);
        for (const std::string& s : states)
          if (j["state"] == s) return j;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "job " << id << " never reached the state asked for";
    return {};
  }
  std::string submit(const json& options = {{"motion", false}, {"execute", false}, {"verify", false}, {"candidates", 1}, {"feedback_rounds", 0}}) {
    auto r = post("/v1/jobs", json{{"order", json::parse(order_text())}, {"options", options}}.dump());
    EXPECT_TRUE(r);
    if (!r) return "";
    EXPECT_EQ(r->status, 202) << r->body;
    return json::parse(r->body).value("id", "");
  }
  std::unique_ptr<Server> server;
  std::unique_ptr<httplib::Client> client;
};

json error_of(const httplib::Result& r) {
  EXPECT_TRUE(r);
  if (!r) return {};
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const json j = json::parse(r->body);
  EXPECT_TRUE(j.contains("error") && j.contains("path")) << r->body;
  return j;
}

TEST_F(ServeTest, HealthzAndPlanAndEvaluate) {
  start(options("plan"));
  auto h = client->Get("/healthz");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
  EXPECT_EQ(json::parse(h->body)["status"], "ok");

  auto p = post("/v1/plan?seed=2", order_text());
  ASSERT_TRUE(p);
  ASSERT_EQ(p->status, 200) << p->body;
  const json plan = json::parse(p->body);
  EXPECT_EQ(plan["metrics"]["items_total"], 8);
  EXPECT_EQ(plan["items"].size(), 8U);
  // The options in the body give the same plan as in the query.
  auto p2 = post("/v1/plan", json{{"order", json::parse(order_text())}, {"options", {{"seed", 2}}}}.dump());
  ASSERT_TRUE(p2);
  ASSERT_EQ(p2->status, 200);
  EXPECT_EQ(json::parse(p2->body)["items"], plan["items"]);

  auto e = post("/v1/evaluate", json{{"order", json::parse(order_text())}, {"plan", plan}}.dump());
  ASSERT_TRUE(e);
  ASSERT_EQ(e->status, 200) << e->body;
  EXPECT_EQ(json::parse(e->body)["items_packed"], plan["metrics"]["items_packed"]);
}

TEST_F(ServeTest, EachErrorCode) {
  start(options("errors"));
  // 400: malformed JSON, a bad order with its path, a bad option, a bad plan.
  json j = error_of(post("/v1/plan", "{\"container\": "));
  // A query parameter that decodes to bytes that are not UTF-8 (the request fuzz target's
  // first finding: the refusal could not be written, 500).
  auto q = post("/v1/plan?planner=robopa%E3k", order_text());
  ASSERT_TRUE(q);
  EXPECT_EQ(q->status, 400) << q->body;
  EXPECT_EQ(error_of(q)["path"], "query.planner");
  EXPECT_EQ(j["path"], "");
  // A number beyond a double's range is malformed JSON too (found by fuzz_order).
  auto big = post("/v1/plan", "{\"units\": 1e400}");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 400);
  EXPECT_NE(error_of(big)["error"].get<std::string>().find("beyond a double's range"), std::string::npos);
  json bad = json::parse(order_text());
  bad["items"][3]["size"][0] = 0;
  auto r = post("/v1/plan", bad.dump());
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(error_of(r)["path"], "items[3].size[0]");
  r = post("/v1/jobs", json{{"order", bad}}.dump());
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(error_of(r)["path"], "order.items[3].size[0]");
  r = post("/v1/plan?clearance=abc", order_text());
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(error_of(r)["path"], "query.clearance");
  r = post("/v1/evaluate", json{{"order", json::parse(order_text())}, {"plan", {{"items", 3}}}}.dump());
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(error_of(r)["path"].get<std::string>().rfind("plan", 0), 0U);
  // 404: no route, no job; 405 with Allow.
  r = client->Get("/v2/nothing");
  EXPECT_EQ(r->status, 404);
  error_of(r);
  r = client->Get("/v1/jobs/0123456789abcdef");
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(error_of(r)["path"], "id");
  r = client->Get("/v1/plan");
  EXPECT_EQ(r->status, 405);
  EXPECT_EQ(r->get_header_value("Allow"), "POST");
  error_of(r);
  // 413: a body over the limit, an order with too many items.
  r = post("/v1/plan", std::string(300 * 1024, ' '));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  json many = json::parse(order_text());
  many["items"][0]["quantity"] = 40;
  r = post("/v1/plan", many.dump());
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(error_of(r)["path"], "items");
  // 415: not JSON.
  r = post("/v1/plan", order_text(), "text/plain");
  EXPECT_EQ(r->status, 415);
  error_of(r);
  // The connection is still good after refusals without reading their bodies.
  r = client->Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(ServeTest, BusyPlansGet429AndAFullQueue503WithRetryAfter) {
  ServerOptions o = options("busy");
  o.plan_slots = 1;
  o.max_waiting_plans = 0;
  o.max_queued_jobs = 1;
  BlockingRunner blocking;
  o.runner = blocking.runner();
  start(o);
  // A slow plan holds the only slot (PSO with many iterations); the next request finds none.
  std::thread slow([&] {
    httplib::Client c("127.0.0.1", server->port());
    c.set_read_timeout(120, 0);
    c.Post("/v1/plan?planner=pso&iterations=100000&particles=200&time_limit_s=3", order_text(), "application/json");
  });
  bool busy = false;
  for (int k = 0; k < 2000 && !busy; ++k) {
    auto m = client->Get("/metrics");
    busy = m && m->body.find("robopack_plan_slots_in_use 1\n") != std::string::npos;
    if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(busy);
  auto r = post("/v1/plan", order_text());
  EXPECT_EQ(r->status, 429);
  EXPECT_EQ(r->get_header_value("Retry-After"), "1");
  error_of(r);
  slow.join();

  const std::string a = submit();
  wait_for(a, {"running"});
  const std::string b = submit();  // queued: the one place in the queue
  r = post("/v1/jobs", json{{"order", json::parse(order_text())}}.dump());
  EXPECT_EQ(r->status, 503);
  EXPECT_FALSE(r->get_header_value("Retry-After").empty());
  error_of(r);
  *blocking.release = true;
  wait_for(b, {"done"});
}

TEST_F(ServeTest, TokenRequiredWhenGiven) {
  ServerOptions o = options("token");
  o.token = "s3cret";
  start(o);
  auto r = client->Get("/metrics");
  EXPECT_EQ(r->status, 401);
  error_of(r);
  r = client->Get("/metrics", {{"Authorization", "Bearer wrong"}});
  EXPECT_EQ(r->status, 401);
  r = client->Get("/metrics", {{"Authorization", "Bearer s3cret"}});
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(client->Get("/healthz")->status, 200);
}

TEST_F(ServeTest, NoTokenOffLoopbackIsRefused) {
  ServerOptions o = options("nottoken");
  o.host = "0.0.0.0";
  Server s(o);
  EXPECT_THROW(s.start(), Error);
}

TEST_F(ServeTest, AJobRunsToDoneWithItsPlanAndReport) {
  start(options("job"));
  const std::string id = submit();
  ASSERT_EQ(id.size(), 32U);
  const json done = wait_for(id, {"done", "failed"});
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["status"], "ok");
  EXPECT_FALSE(done["summary"].get<std::string>().empty());
  EXPECT_EQ(done["progress"], 1.0);
  auto plan = client->Get(("/v1/jobs/" + id + "/plan").c_str());
  ASSERT_EQ(plan->status, 200);
  EXPECT_EQ(json::parse(plan->body)["items"].size(), 8U);
  auto report = client->Get(("/v1/jobs/" + id + "/report").c_str());
  if (done["results"].contains("report")) {
    ASSERT_EQ(report->status, 200);
    EXPECT_EQ(report->get_header_value("Content-Type"), "text/html; charset=utf-8");
    EXPECT_NE(report->body.find("robopack-data"), std::string::npos);
  } else {
    EXPECT_EQ(report->status, 404);  // built without the viewer
  }
  // Motion was off: no trajectories.
  EXPECT_EQ(client->Get(("/v1/jobs/" + id + "/trajectories").c_str())->status, 404);
  // A done job cannot be cancelled.
  EXPECT_EQ(client->Delete(("/v1/jobs/" + id).c_str())->status, 409);
}

TEST_F(ServeTest, AJobSplitOverBoxesListsEachBoxsResults) {
  start(options("boxes"));
  const json opts = {{"motion", false}, {"execute", false}, {"verify", false}, {"candidates", 1},
                     {"feedback_rounds", 0}, {"boxes", {{0.25, 0.25, 0.25}}}, {"max_boxes", 3}};
  auto r = post("/v1/jobs", json{{"order", json::parse(order_text("order.json"))}, {"options", opts}}.dump());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string id = json::parse(r->body)["id"];
  const json done = wait_for(id, {"done", "failed"});
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["status"], "ok");
  EXPECT_EQ(done["summary"], "ok: 11 of 11 items packed in 2 boxes");
  ASSERT_EQ(done["results"]["boxes"].size(), 2U) << done.dump();
  std::size_t items = 0;
  for (const json& box : done["results"]["boxes"]) {
    auto plan = client->Get(box["plan"].get<std::string>().c_str());
    ASSERT_EQ(plan->status, 200);
    items += json::parse(plan->body)["items"].size();
  }
  EXPECT_EQ(items, 11U);
  // The job's own plan route says where the plans are; a box it does not have is 404.
  const json whole = error_of(client->Get(("/v1/jobs/" + id + "/plan").c_str()));
  EXPECT_NE(whole["error"].get<std::string>().find("/boxes/K/plan"), std::string::npos) << whole.dump();
  EXPECT_EQ(client->Get(("/v1/jobs/" + id + "/boxes/3/plan").c_str())->status, 404);
}

TEST_F(ServeTest, CancelARunningAndAQueuedJob) {
  ServerOptions o = options("cancel");
  BlockingRunner blocking;
  o.runner = blocking.runner();
  start(o);
  const std::string a = submit(), b = submit();
  const json running = wait_for(a, {"running"});
  EXPECT_EQ(running["stage"], "hold");
  // The queued one is cancelled at once, the running one when it sees it.
  auto r = client->Delete(("/v1/jobs/" + b).c_str());
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(json::parse(r->body)["state"], "cancelled");
  r = client->Delete(("/v1/jobs/" + a).c_str());
  ASSERT_EQ(r->status, 202);
  EXPECT_EQ(json::parse(r->body)["cancel_requested"], true);
  const json cancelled = wait_for(a, {"cancelled"});
  EXPECT_NE(cancelled["error"].get<std::string>().find("DELETE"), std::string::npos);
  EXPECT_EQ(client->Get(("/v1/jobs/" + a + "/plan").c_str())->status, 409);
}

TEST_F(ServeTest, StopRequeuesRunningJobsAndARestartRunsThem) {
  ServerOptions o = options("restart");
  BlockingRunner blocking;
  o.runner = blocking.runner();
  start(o);
  const std::string a = submit(), b = submit();
  wait_for(a, {"running"});
  server->stop();  // grace 0.2 s: a is cancelled and queued again, b stays queued
  server.reset();
  {
    JobStore store(o.data / "jobs.db");
    EXPECT_EQ(store.get(a)->state, "queued");
    EXPECT_NE(store.get(a)->note.find("server stop"), std::string::npos);
    EXPECT_EQ(store.get(b)->state, "queued");
    // A crash: a job left running by a server that died.
    ASSERT_TRUE(store.insert("c0ffee", json{{"order", json::parse(order_text())}}.dump(), 100));
    ASSERT_TRUE(store.start("c0ffee"));
  }
  *blocking.release = true;
  start(o);
  for (const std::string& id : {a, b, std::string("c0ffee")}) {
    const json j = wait_for(id, {"done"});
    EXPECT_EQ(j["summary"], "released");
  }
  const json c = json::parse(client->Get("/v1/jobs/c0ffee")->body);
  EXPECT_NE(c["note"].get<std::string>().find("re-queued"), std::string::npos);
  EXPECT_EQ(c["attempts"], 2);
}

TEST_F(ServeTest, AJobStartedTooOftenFailsWithTheReason) {
  ServerOptions o = options("attempts");
  o.max_attempts = 1;
  {
    fs::create_directories(o.data);
    JobStore store(o.data / "jobs.db");
    ASSERT_TRUE(store.insert("dead", json{{"order", json::parse(order_text())}}.dump(), 100));
    ASSERT_TRUE(store.start("dead"));
  }
  start(o);
  const json j = json::parse(client->Get("/v1/jobs/dead")->body);
  EXPECT_EQ(j["state"], "failed");
  EXPECT_NE(j["error"].get<std::string>().find("server stopped"), std::string::npos);
}

TEST_F(ServeTest, FiveHundredConcurrentPlansFromSixteenClients) {
  ServerOptions o = options("concurrent");
  o.http_threads = 32;
  start(o);
  // A small order (3 items): the test is about the service, not the planner.
  json small = json::parse(order_text());
  small["items"].erase(small["items"].begin() + 3, small["items"].end());
  const std::string body = small.dump();
  std::atomic<int> ok{0}, errors{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 16; ++c)
    clients.emplace_back([&, c] {
      httplib::Client cli("127.0.0.1", server->port());
      cli.set_read_timeout(120, 0);
      for (int k = c; k < 500; k += 16) {
        auto r = cli.Post(("/v1/plan?seed=" + std::to_string(k % 5 + 1)).c_str(), body, "application/json");
        (r && r->status == 200 && json::parse(r->body)["items"].size() == 3 ? ok : errors)++;
      }
    });
  for (std::thread& t : clients) t.join();
  EXPECT_EQ(ok, 500);
  EXPECT_EQ(errors, 0);
  // The server counts a request after its response is sent: wait for the last ones.
  std::string m;
  for (int k = 0; k < 200; ++k) {
    m = client->Get("/metrics")->body;
    if (m.find("robopack_http_request_duration_seconds_count{route=\"/v1/plan\"} 500\n") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_NE(m.find("robopack_http_requests_total{route=\"/v1/plan\",code=\"200\"} 500\n"), std::string::npos) << m;
  EXPECT_NE(m.find("robopack_http_request_duration_seconds_count{route=\"/v1/plan\"} 500\n"), std::string::npos);
  EXPECT_NE(m.find("robopack_jobs{state=\"queued\"} 0\n"), std::string::npos);
}

}  // namespace
}  // namespace robopack::serve
