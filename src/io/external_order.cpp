#include "robopack/io/external_order.hpp"

#include "json_path.hpp"

#include <set>

namespace robopack::io {
namespace {

using detail::Node;
using nlohmann::json;

json mm3(const Node& n) {
  n.require_array();
  if (n.value().size() != 3) n.fail("must be an array of 3 lengths in mm");
  json out = json::array();
  for (std::size_t k = 0; k < 3; ++k) {
    n.at(k).positive();
    out.push_back(n.at(k).value());  // as written (an integer stays one)
  }
  return out;
}

json types(const Node& n) {
  n.require_array();
  std::set<std::string> seen;
  json out = json::array();
  for (std::size_t k = 0; k < n.value().size(); ++k) {
    const Node t = n.at(k);
    const std::string s = t.string();
    if (s != "rigid" && s != "deformable" && s != "breakable")
      t.fail("unknown type '" + s + "' (the format's types are rigid, deformable, breakable; [] is other)");
    if (!seen.insert(s).second) t.fail("type '" + s + "' listed twice");
    out.push_back(s);
  }
  return out;
}

// The paper's three rules (core/rule.hpp, paper_rules()), in the order format's mm.
json paper_rules_json() {
  return json::parse(R"([
    {"id": "nothing-under-rigid", "description": "Nothing under a rigid item",
     "subject": ["rigid"], "relation": "below", "object": ["any"], "penalty": 3},
    {"id": "nothing-on-deformable", "description": "Nothing on top of a deformable item",
     "subject": ["deformable"], "relation": "above", "object": ["any"], "penalty": 1},
    {"id": "no-rigid-around-breakable", "description": "No rigid item around a breakable item",
     "subject": ["breakable"], "relation": "around", "object": ["rigid"], "penalty": 3, "margin": 10}])");
}

}  // namespace

json convert_external_order(const json& j, const std::string& source, const std::string& name) {
  const Node root(j, source, "");
  root.allow_only({"container", "rules", "items", "meta"});
  json out = {{"format", "robopack.order/1"}, {"name", name}, {"units", "mm"}, {"mass_units", "g"}};
  out["container"] = {{"size", mm3(root.member("container"))}};

  const Node items = root.member("items");
  items.require_array();
  if (items.value().empty()) items.fail("must list at least one item");
  std::set<std::string> ids;
  out["items"] = json::array();
  for (std::size_t i = 0; i < items.value().size(); ++i) {
    const Node n = items.at(i);
    n.allow_only({"id", "name", "size", "mass_g", "types"});
    const Node idn = n.member("id");
    const std::string id = idn.string();
    if (id.empty()) idn.fail("must not be empty");
    if (!ids.insert(id).second) idn.fail("duplicate id '" + id + "'");
    json item = {{"id", id}};
    if (n.has("name")) item["name"] = n.member("name").string();
    item["size"] = mm3(n.member("size"));
    n.member("mass_g").positive();
    item["mass"] = n.member("mass_g").value();
    item["types"] = n.has("types") ? types(n.member("types")) : json::array();
    out["items"].push_back(std::move(item));
  }

  const Node rules = root.member("rules");
  if (rules.string() != "paper")
    rules.fail("unknown rule set '" + rules.string() + "' (the format defines only \"paper\")");
  out["rules"] = paper_rules_json();
  return out;
}

}  // namespace robopack::io
