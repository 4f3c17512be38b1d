#include "robopack/serve/metrics.hpp"
#include "robopack/serve/requests.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"

#include <gtest/gtest.h>

namespace robopack::serve {
namespace {

nlohmann::json paper_order() {
  return io::parse_json_text(io::read_text_file(std::string(ROBOPACK_SOURCE_DIR) + "/examples/paper/sim-1-same-rigid.json"),
                             "order");
}

/// The code and path of the BadRequest `f` throws.
template <class F>
std::pair<int, std::string> refusal(F f) {
  try {
    f();
  } catch (const BadRequest& e) {
    return {e.code(), e.path()};
  }
  return {0, "(nothing thrown)"};
}

TEST(ServeRequests, BodyMustBeAJsonObject) {
  EXPECT_EQ(refusal([] { parse_body("{\"a\": "); }), std::make_pair(400, std::string()));
  EXPECT_EQ(refusal([] { parse_body("[1, 2]"); }), std::make_pair(400, std::string()));
  EXPECT_TRUE(parse_body("{\"a\": 1}").is_object());
  // As in the files: a key named twice is refused with its path, not silently the last one.
  const auto twice = refusal([] { parse_body("{\"order\": {\"units\": \"mm\", \"units\": \"m\"}}"); });
  EXPECT_EQ(twice.first, 400);
  EXPECT_EQ(twice.second, "order.units");
  try {
    parse_body("{\n  \"a\": [1,\n  ]}");
    ADD_FAILURE() << "malformed JSON accepted";
  } catch (const BadRequest& e) {
    EXPECT_NE(std::string(e.what()).find("malformed JSON at line 3, column 3"), std::string::npos) << e.what();
  }
}

TEST(ServeRequests, OrderErrorsNameTheirPathInTheRequest) {
  nlohmann::json order = paper_order();
  order["items"][2]["size"][1] = -5;
  const RequestLimits limits;
  EXPECT_EQ(refusal([&] { read_order(order, "", limits); }), std::make_pair(400, std::string("items[2].size[1]")));
  EXPECT_EQ(refusal([&] { read_order(order, "order", limits); }),
            std::make_pair(400, std::string("order.items[2].size[1]")));
  EXPECT_EQ(refusal([&] { read_order(nlohmann::json::array(), "order", limits); }),
            std::make_pair(400, std::string("order")));
}

TEST(ServeRequests, TooManyItemsIs413AtItems) {
  RequestLimits limits;
  limits.max_items = 7;
  EXPECT_EQ(refusal([&] { read_order(paper_order(), "order", limits); }), std::make_pair(413, std::string("order.items")));
  limits.max_items = 8;
  EXPECT_EQ(read_order(paper_order(), "order", limits).items.size(), 8U);
}

TEST(ServeRequests, PlanSettingsFromTheQueryAreTypedAndChecked) {
  const nlohmann::json q = query_to_json({{"seed", "7"}, {"brace", "true"}, {"clearance", "0.001"}, {"planner", "pso"}});
  EXPECT_EQ(q["seed"], 7);
  EXPECT_EQ(q["brace"], true);
  const RequestLimits limits;
  const pack::PlanOptions s = read_plan_options(q, "query", limits);
  EXPECT_EQ(s.seed, 7U);
  EXPECT_TRUE(s.brace);
  EXPECT_DOUBLE_EQ(s.clearance, 0.001);
  EXPECT_EQ(s.planner, pack::Planner::pso);
  // Found by the request fuzz target: a parameter that is not UTF-8 (a decoded %E3) made the
  // refusal's message unwritable (500); a parameter given twice silently took the last value.
  EXPECT_EQ(refusal([&] { read_plan_options(query_to_json({{"planner", "robopa\xe3k"}}), "query", limits); }),
            std::make_pair(400, std::string("query.planner")));
  EXPECT_EQ(refusal([&] { query_to_json({{"s\xe3", "1"}}); }), std::make_pair(400, std::string("query")));
  EXPECT_EQ(refusal([&] { query_to_json({{"seed", "1"}, {"seed", "2"}}); }),
            std::make_pair(400, std::string("query.seed")));
  EXPECT_EQ(refusal([&] { read_plan_options({{"sead", 1}}, "query", limits); }),
            std::make_pair(400, std::string("query.sead")));
  EXPECT_EQ(refusal([&] { read_plan_options({{"clearance", "2mm"}}, "options", limits); }),
            std::make_pair(400, std::string("options.clearance")));
  EXPECT_EQ(refusal([&] { read_plan_options({{"time_limit_s", 1e6}}, "options", limits); }),
            std::make_pair(400, std::string("options.time_limit_s")));
  EXPECT_EQ(refusal([&] { read_plan_options({{"particles", 10}}, "options", limits); }),
            std::make_pair(400, std::string("options.particles")));
  // Job options are not plan options.
  EXPECT_EQ(refusal([&] { read_plan_options({{"motion", false}}, "options", limits); }),
            std::make_pair(400, std::string("options.motion")));
  const pack::PackOptions j = read_pack_options({{"motion", false}, {"execute", false}, {"seed", 3}}, "options", limits);
  EXPECT_FALSE(j.motion);
  EXPECT_EQ(j.plan.seed, 3U);
  EXPECT_EQ(refusal([&] { read_pack_options({{"motion", false}}, "options", limits); }),
            std::make_pair(400, std::string("options.execute")));
  // Offered boxes: [width, depth, height] in m, each side checked with its path.
  const pack::PackOptions b = read_pack_options({{"boxes", {{0.4, 0.3, 0.25}, {0.6, 0.4, 0.4}}}}, "options", limits);
  ASSERT_EQ(b.boxes.size(), 2U);
  EXPECT_DOUBLE_EQ(b.boxes[1].z(), 0.4);
  EXPECT_EQ(refusal([&] { read_pack_options({{"boxes", {{0.4, 0.3, 0.25}, {0.6, 40, 0.4}}}}, "options", limits); }),
            std::make_pair(400, std::string("options.boxes[1][1]")));
  EXPECT_EQ(refusal([&] { read_pack_options({{"boxes", {{0.4, 0.3}}}}, "options", limits); }),
            std::make_pair(400, std::string("options.boxes[0]")));
  EXPECT_EQ(refusal([&] { read_pack_options({{"boxes", nlohmann::json::array()}}, "options", limits); }),
            std::make_pair(400, std::string("options.boxes")));
}

TEST(ServeRequests, PlanJsonIsThePlanFileWithItsMetrics) {
  const Order order = read_order(paper_order(), "", RequestLimits{});
  const nlohmann::json plan = plan_json(order, pack::PlanOptions{});
  ASSERT_TRUE(plan.contains("metrics"));
  EXPECT_EQ(plan["metrics"]["items_total"], 8);
  EXPECT_EQ(plan["items"].size(), 8U);
  // Same seed, same plan.
  EXPECT_EQ(plan_json(order, pack::PlanOptions{})["items"], plan["items"]);
}

TEST(ServeMetrics, PrometheusTextCountsAndBuckets) {
  Metrics m;
  m.record("/v1/plan", 200, 0.003);
  m.record("/v1/plan", 200, 0.2);
  m.record("/v1/plan", 400, -1);
  m.job_finished("done");
  const std::string t = m.text([] {
    return std::vector<Metrics::Gauge>{{"robopack_job_queue_depth", "Jobs waiting.", {{"", 3}}}};
  });
  EXPECT_NE(t.find("robopack_http_requests_total{route=\"/v1/plan\",code=\"200\"} 2\n"), std::string::npos) << t;
  EXPECT_NE(t.find("robopack_http_requests_total{route=\"/v1/plan\",code=\"400\"} 1\n"), std::string::npos);
  // Cumulative buckets: 0.003 is in le=0.005 and above; 0.2 from le=0.25.
  EXPECT_NE(t.find("robopack_http_request_duration_seconds_bucket{route=\"/v1/plan\",le=\"0.0025\"} 0\n"), std::string::npos);
  EXPECT_NE(t.find("robopack_http_request_duration_seconds_bucket{route=\"/v1/plan\",le=\"0.005\"} 1\n"), std::string::npos);
  EXPECT_NE(t.find("robopack_http_request_duration_seconds_bucket{route=\"/v1/plan\",le=\"0.25\"} 2\n"), std::string::npos);
  EXPECT_NE(t.find("robopack_http_request_duration_seconds_count{route=\"/v1/plan\"} 2\n"), std::string::npos);
  EXPECT_NE(t.find("robopack_jobs_finished_total{state=\"done\"} 1\n"), std::string::npos);
  EXPECT_NE(t.find("# TYPE robopack_job_queue_depth gauge\nrobopack_job_queue_depth 3\n"), std::string::npos);
}

}  // namespace
}  // namespace robopack::serve
