// The two planning calls of the service's requests (POST /v1/plan, /v1/evaluate), apart from
// the request reader (requests.cpp), which the fuzz target links without the planners.
#include "robopack/serve/requests.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/pack/plan.hpp"

namespace robopack::serve {

nlohmann::json plan_json(const Order& order, const pack::PlanOptions& options) {
  const Plan plan = pack::plan(order, options);
  const arrange::Metrics metrics = arrange::evaluate(order, plan);
  return io::plan_to_json(order, plan, &metrics);
}

nlohmann::json evaluate_json(const Order& order, const Plan& plan) {
  return io::metrics_to_json(order, arrange::evaluate(order, plan));
}

}  // namespace robopack::serve
