#include "robopack/io/plan_json.hpp"

#include "json_path.hpp"
#include "robopack/arrange/sequence.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/limits.hpp"
#include "robopack/io/order_json.hpp"

#include <cstdint>
#include <cstdio>
#include <map>
#include <set>

namespace robopack::io {

using detail::Node;
using nlohmann::json;

namespace {
json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

/// A plan's 3-vector [m] ("what" names its axes for the message), each |x| <= kMaxCoordinate.
Vec3 vec3(const Node& n, const char* what) {
  n.require_array();
  if (n.value().size() != 3) n.fail(std::string("must hold 3 numbers (") + what + ") [m]");
  Vec3 v;
  for (int a = 0; a < 3; ++a) v[a] = n.at(a).bounded(1.0, -limits::kMaxCoordinate, limits::kMaxCoordinate, "m", "-100 m and 100 m");
  return v;
}

std::string names(OrientationSet set) {
  std::string s;
  for (Orientation o : kAllOrientations)
    if (set.contains(o)) s += (s.empty() ? "" : ", ") + std::string(to_string(o));
  return s;
}

std::string mm3(const Vec3& v) {
  return Node::format(1e3 * v.x()) + " x " + Node::format(1e3 * v.y()) + " x " + Node::format(1e3 * v.z()) + " mm";
}

/// Whether two sizes written by robopack agree (the file keeps full precision; 1 um slack).
bool same_size(const Vec3& a, const Vec3& b) { return (a - b).cwiseAbs().maxCoeff() <= 1e-6; }
}  // namespace

json plan_to_json(const Order& order, const Plan& plan, const arrange::Metrics* metrics) {
  if (plan.placements.size() != order.items.size())
    throw Error("plan_to_json: the plan has " + std::to_string(plan.placements.size()) +
                " placements for " + std::to_string(order.items.size()) + " items");
  json j;
  j["format"] = "robopack.plan/1";
  j["order"] = order.name;
  j["units"] = "m";
  j["container"] = {{"size", vec(order.container.size)}};
  j["items"] = json::array();
  for (std::size_t i = 0; i < order.items.size(); ++i) {
    const Placement& p = plan.placements[i];
    json ji = {{"id", order.items[i].id}, {"packed", p.packed}};
    if (p.packed) {
      if (!p.position.allFinite())
        throw Error("plan_to_json: item '" + order.items[i].id + "' has a position that is not finite");
      ji["position"] = vec(p.position);
      ji["orientation"] = std::string(to_string(p.orientation));
      ji["size"] = vec(plan.placed_size(order, static_cast<int>(i)));
      if (p.cup > 0) ji["cup"] = p.cup;
    } else {
      ji["reason"] = p.reason;
    }
    j["items"].push_back(ji);
  }
  j["sequence"] = json::array();
  for (int i : plan.sequence) j["sequence"].push_back(order.items[i].id);
  const PlannerSummary& s = plan.summary;
  j["summary"] = {{"planner", s.planner},     {"seed", s.seed},
                  {"time_s", s.time_s},       {"iterations", s.iterations},
                  {"evaluations", s.evaluations}, {"success", s.success},
                  {"message", s.message}};
  if (metrics) {
    j["status"] = std::string(to_string(arrange::status_of(*metrics)));
    j["metrics"] = metrics_to_json(order, *metrics);
  }
  return j;
}

Plan parse_plan(const json& j, const Order& order, const std::string& source) {
  const Node root(j, source, "");
  root.allow_only({"format", "order", "units", "status", "container", "items", "sequence", "summary", "metrics"});
  if (root.has("format")) {
    const Node f = root.member("format");
    if (f.string() != "robopack.plan/1") f.fail("unsupported format '" + f.string() + "' (expected \"robopack.plan/1\")");
  }
  if (root.has("units") && root.member("units").string() != "m")
    root.member("units").fail("plans are in metres: must be \"m\"");

  if (root.has("container")) {
    const Node c = root.member("container");
    c.allow_only({"size"});
    const Vec3 size = vec3(c.member("size"), "W, D, H");
    if (!same_size(size, order.container.size))
      c.member("size").fail("the plan is for a container of " + mm3(size) + ", the order's is " +
                            mm3(order.container.size));
  }
  if (root.has("order")) root.member("order").string(limits::kMaxTextLength);

  Plan plan;
  plan.placements.resize(order.items.size());
  std::vector<bool> seen(order.items.size(), false);
  const Node items = root.member("items");
  items.require_array(order.items.size(), "items (the order's count)");
  for (std::size_t k = 0; k < items.value().size(); ++k) {
    const Node n = items.at(k);
    n.allow_only({"id", "packed", "position", "orientation", "size", "cup", "reason"});
    const Node idn = n.member("id");
    const auto idx = order.find_item(idn.string());
    if (!idx) idn.fail("no item '" + idn.string() + "' in the order");
    if (seen[*idx]) idn.fail("item '" + idn.string() + "' is listed twice");
    seen[*idx] = true;
    Placement& p = plan.placements[*idx];
    p.packed = n.member("packed").boolean();
    if (p.packed) {
      p.position = vec3(n.member("position"), "x, y, z");
      const Node on = n.member("orientation");
      const auto o = parse_orientation(on.string());
      if (!o) on.fail("unknown orientation '" + on.string() + "' (use WDH, DWH, WHD, HWD, DHW, HDW)");
      const Item& item = order.items[*idx];
      if (!item.orientations.contains(*o))
        on.fail("item '" + item.id + "' may not stand " + on.string() + ": its order allows " +
                names(item.orientations) + (item.orientations == OrientationSet::keeping_vertical(2) ? " (this_side_up)" : ""));
      p.orientation = *o;
      if (n.has("size")) {
        const Vec3 placed = oriented_size(item.size, *o);
        const Vec3 size = vec3(n.member("size"), "along x, y, z");
        if (!same_size(size, placed))
          n.member("size").fail("item '" + item.id + "' stands " + mm3(placed) + " in " + on.string() +
                                " by its order, the plan says " + mm3(size));
      }
      // The cup's lip diameter [m] (the plan's units): between 5 mm and 1 m (PlanOptions::cup_diameter's bound).
      if (n.has("cup")) p.cup = n.member("cup").bounded(1.0, 0.005, 1.0, "m", "0.005 and 1 m");
    } else if (n.has("reason")) {
      p.reason = n.member("reason").string(limits::kMaxTextLength);
    }
  }
  for (std::size_t i = 0; i < order.items.size(); ++i)
    if (!seen[i]) items.fail("item '" + order.items[i].id + "' of the order is missing");

  if (root.has("sequence")) {
    const Node seq = root.member("sequence");
    seq.require_array(order.items.size(), "items (the order's count)");
    std::set<int> in_seq;
    for (std::size_t k = 0; k < seq.value().size(); ++k) {
      const Node e = seq.at(k);
      const auto idx = order.find_item(e.string());
      if (!idx) e.fail("no item '" + e.string() + "' in the order");
      if (!plan.placements[*idx].packed) e.fail("item '" + e.string() + "' is not packed");
      if (!in_seq.insert(*idx).second) e.fail("item '" + e.string() + "' is listed twice");
      plan.sequence.push_back(*idx);
    }
    for (std::size_t i = 0; i < order.items.size(); ++i)
      if (plan.placements[i].packed && !in_seq.count(static_cast<int>(i)))
        seq.fail("packed item '" + order.items[i].id + "' is missing from the sequence");
  } else {
    plan.sequence = arrange::bottom_up_sequence(order, plan);
  }

  if (root.has("summary")) {
    const Node s = root.member("summary");
    s.allow_only({"planner", "seed", "time_s", "iterations", "evaluations", "success", "message"});
    PlannerSummary& ps = plan.summary;
    if (s.has("planner")) ps.planner = s.member("planner").string();
    if (s.has("seed")) {
      const Node sn = s.member("seed");
      if (!sn.value().is_number_unsigned()) sn.fail("must be a non-negative integer");
      ps.seed = sn.value().get<std::uint64_t>();
    }
    if (s.has("time_s")) ps.time_s = s.member("time_s").non_negative();
    if (s.has("iterations")) ps.iterations = s.member("iterations").integer();
    if (s.has("evaluations")) ps.evaluations = s.member("evaluations").integer();
    if (s.has("success")) ps.success = s.member("success").boolean();
    if (s.has("message")) ps.message = s.member("message").string();
  }
  return plan;
}

Plan read_plan_file(const std::filesystem::path& path, const Order& order) {
  const std::string source = path.string();
  return parse_plan(parse_json_text(read_text_file(path), source), order, source);
}

std::string plan_digest(const Order& order, const Plan& plan) {
  json j = json::array();
  j.push_back(vec(order.container.size));
  for (std::size_t i = 0; i < order.items.size() && i < plan.placements.size(); ++i) {
    const Placement& p = plan.placements[i];
    j.push_back({order.items[i].id, vec(order.items[i].size), p.packed});
    if (p.packed) {
      j.back().push_back(vec(p.position));
      j.back().push_back(std::string(to_string(p.orientation)));
    }
  }
  j.push_back(plan.sequence);
  const std::string text = j.dump();  // doubles in their shortest round-trip form
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

json metrics_to_json(const Order& order, const arrange::Metrics& m) {
  auto id = [&](int i) { return i >= 0 && i < static_cast<int>(order.items.size()) ? order.items[i].id : std::string("?"); };
  json j;
  j["items_total"] = m.items_total;
  j["items_packed"] = m.items_packed;
  j["overlap_volume_m3"] = m.overlap_volume;
  j["outside_volume_m3"] = m.outside_volume;
  j["unsupported_area_m2"] = m.unsupported_area;
  j["paper_unsupported_area_m2"] = m.paper_unsupported_area;
  j["rule_violations"] = m.rule_violations;
  j["violations"] = json::array();
  for (const rules::Violation& v : m.violations) {
    const Rule* r = v.rule >= 0 && v.rule < static_cast<int>(order.rules.size()) ? &order.rules[v.rule] : nullptr;
    j["violations"].push_back({{"rule", r ? r->id : std::string("?")},
                               {"hard", r ? r->hard : false},
                               {"item", id(v.item)},
                               {"other", id(v.other)}});
  }
  j["cog_m"] = vec(m.cog);
  j["cog_height_m"] = m.cog_height;
  j["cog_offset_m"] = m.cog_offset;
  j["min_support_ratio"] = m.min_support_ratio;
  j["unstable_items"] = m.unstable_items;
  j["utilization"] = m.utilization;
  j["fill_height_m"] = m.fill_height;
  j["objective_F"] = m.paper.f;
  j["paper"] = {{"V_overlap", m.paper.v_overlap}, {"d_COG", m.paper.d_cog},
                {"S_contact", m.paper.s_contact}, {"C", m.paper.c},
                {"F_overlap", m.paper.f_overlap}, {"F_COG", m.paper.f_cog},
                {"F_contact", m.paper.f_contact}, {"F_type", m.paper.f_type},
                {"F", m.paper.f}};
  j["items"] = json::array();
  for (const arrange::ItemMetrics& im : m.per_item) {
    json s = json::array();
    for (int k : im.supporters) s.push_back(id(k));
    j["items"].push_back({{"id", id(im.item)},
                          {"on_floor", im.on_floor},
                          {"supporters", s},
                          {"support_ratio", im.support_ratio},
                          {"unsupported_area_m2", im.unsupported_area},
                          {"paper_unsupported_area_m2", im.paper_unsupported_area},
                          {"stable", im.stable}});
  }
  return j;
}

}  // namespace robopack::io
