#include "robopack/io/order_json.hpp"

#include "json_path.hpp"
#include "robopack/core/error.hpp"

#include <fstream>
#include <set>
#include <sstream>

namespace robopack::io {

using detail::Node;
using nlohmann::json;

namespace {

/// Length unit factor to metres.
double length_factor(const Node& n) {
  const std::string u = n.string();
  if (u == "m") return 1.0;
  if (u == "cm") return 0.01;
  if (u == "mm") return 0.001;
  n.fail("unknown length unit '" + u + "' (use \"mm\", \"cm\" or \"m\")");
}

double mass_factor(const Node& n) {
  const std::string u = n.string();
  if (u == "kg") return 1.0;
  if (u == "g") return 0.001;
  n.fail("unknown mass unit '" + u + "' (use \"g\" or \"kg\")");
}

Vec3 size3(const Node& n, double factor) {
  n.require_array();
  if (n.value().size() != 3) n.fail("must hold 3 numbers (W, D, H), got " + std::to_string(n.value().size()));
  Vec3 s;
  for (int k = 0; k < 3; ++k) s[k] = n.at(k).positive() * factor;
  return s;
}

/// A type list: names of handling types; "any" (selectors only) means every type.
TypeSet type_list(const Node& n, bool selector) {
  n.require_array();
  TypeSet t;
  for (std::size_t k = 0; k < n.value().size(); ++k) {
    const Node e = n.at(k);
    const std::string name = e.string();
    if (selector && name == "any") {
      t = TypeSet::any();
      continue;
    }
    const auto type = parse_handling_type(name);
    if (!type)
      e.fail("unknown type '" + name + "' (use rigid, deformable, breakable, other" +
             (selector ? ", any)" : ")"));
    t.insert(*type);
  }
  if (selector && t.empty()) n.fail("must name at least one type (or \"any\")");
  return t;
}

std::string mm_size(const Vec3& s) {
  std::ostringstream o;
  o << s.x() * 1000 << " x " << s.y() * 1000 << " x " << s.z() * 1000 << " mm";
  return o.str();
}

}  // namespace

Order parse_order(const json& j, const std::string& source) {
  const Node root(j, source, "");
  root.allow_only({"format", "name", "units", "mass_units", "container", "items", "rules"});
  if (root.has("format")) {
    const Node f = root.member("format");
    if (f.string() != "robopack.order/1") f.fail("unsupported format '" + f.string() + "' (expected \"robopack.order/1\")");
  }
  Order order;
  if (root.has("name")) order.name = root.member("name").string();
  // Units are never guessed: a shop order in millimetres read as metres would be a 350 m box.
  root.require_object();
  if (!root.has("units"))
    throw Error(source + ": units: missing: robopack never guesses units; say which unit every size is in, "
                         "e.g. \"units\": \"mm\" (mm, cm or m)");
  if (!root.has("mass_units"))
    throw Error(source + ": mass_units: missing: robopack never guesses units; say which unit every mass is in, "
                         "e.g. \"mass_units\": \"g\" (g or kg)");
  const double lf = length_factor(root.member("units"));
  const double mf = mass_factor(root.member("mass_units"));

  // Container.
  const Node c = root.member("container");
  c.allow_only({"size", "wall_thickness", "max_payload"});
  order.container.size = size3(c.member("size"), lf);
  if (c.has("wall_thickness")) order.container.wall_thickness = c.member("wall_thickness").positive() * lf;
  if (c.has("max_payload")) order.container.max_payload = c.member("max_payload").non_negative() * mf;

  // Items, quantities expanded.
  const Node items = root.member("items");
  items.require_array();
  if (items.value().empty()) items.fail("must list at least one item");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < items.value().size(); ++i) {
    const Node n = items.at(i);
    n.allow_only({"id", "name", "size", "mass", "types", "orientations", "this_side_up", "quantity",
                  "graspable_from_top"});
    Item item;
    const Node idn = n.member("id");
    item.id = idn.string();
    if (item.id.empty()) idn.fail("must not be empty");
    item.name = n.has("name") ? n.member("name").string() : item.id;
    item.size = size3(n.member("size"), lf);
    item.mass = n.member("mass").positive() * mf;
    item.types = normalized_types(n.has("types") ? type_list(n.member("types"), false) : TypeSet{});
    if (n.has("orientations") && n.has("this_side_up"))
      n.member("this_side_up").fail("give either 'orientations' or 'this_side_up', not both");
    if (n.has("orientations")) {
      const Node os = n.member("orientations");
      os.require_array();
      item.orientations = OrientationSet::none();
      for (std::size_t k = 0; k < os.value().size(); ++k) {
        const Node e = os.at(k);
        const auto o = parse_orientation(e.string());
        if (!o) e.fail("unknown orientation '" + e.string() + "' (use WDH, DWH, WHD, HWD, DHW, HDW)");
        item.orientations.insert(*o);
      }
      if (item.orientations.empty()) os.fail("must allow at least one orientation");
    }
    if (n.has("this_side_up") && n.member("this_side_up").boolean())
      item.orientations = OrientationSet::keeping_vertical(2);
    if (n.has("graspable_from_top")) item.graspable_from_top = n.member("graspable_from_top").boolean();
    long long quantity = 1;
    if (n.has("quantity")) {
      const Node q = n.member("quantity");
      quantity = q.integer();
      if (quantity < 1 || quantity > 10000) q.fail("must be between 1 and 10000 (got " + std::to_string(quantity) + ")");
    }
    if (!fits_somehow(item, order.container))
      n.fail("item '" + item.id + "' (" + mm_size(item.size) + ") is larger than the container (" +
             mm_size(order.container.size) + ") in every allowed orientation");
    for (long long q = 1; q <= quantity; ++q) {
      Item copy = item;
      if (quantity > 1) copy.id = item.id + "#" + std::to_string(q);
      if (!ids.insert(copy.id).second) idn.fail("duplicate id '" + copy.id + "'");
      order.items.push_back(std::move(copy));
    }
  }

  // Rules: the paper's three unless the order lists its own (an empty list means none).
  if (!root.has("rules")) {
    order.rules = paper_rules();
  } else {
    const Node rules = root.member("rules");
    rules.require_array();
    std::set<std::string> rule_ids;
    for (std::size_t k = 0; k < rules.value().size(); ++k) {
      const Node n = rules.at(k);
      n.allow_only({"id", "description", "subject", "relation", "object", "penalty", "hard", "margin"});
      Rule r;
      const Node idn = n.member("id");
      r.id = idn.string();
      if (r.id.empty()) idn.fail("must not be empty");
      if (!rule_ids.insert(r.id).second) idn.fail("duplicate rule id '" + r.id + "'");
      if (n.has("description")) r.description = n.member("description").string();
      r.subject = type_list(n.member("subject"), true);
      const Node rel = n.member("relation");
      const auto relation = parse_relation(rel.string());
      if (!relation)
        rel.fail("unknown relation '" + rel.string() + "' (use on_top_of, under, above, below, around)");
      r.relation = *relation;
      r.object = type_list(n.member("object"), true);
      r.penalty = n.has("penalty") ? n.member("penalty").non_negative() : 1.0;
      r.hard = n.has("hard") ? n.member("hard").boolean() : false;
      if (n.has("margin")) r.margin = n.member("margin").non_negative() * lf;
      order.rules.push_back(std::move(r));
    }
  }
  return order;
}

json parse_json_text(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the error; give line and column too.
    std::size_t line = 1, col = 1;
    for (std::size_t k = 0; k + 1 < e.byte && k < text.size(); ++k) {
      if (text[k] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    const auto pos = what.find("parse error");
    throw Error(source + ": malformed JSON at line " + std::to_string(line) + ", column " +
                std::to_string(col) + ": " + (pos == std::string::npos ? what : what.substr(pos)));
  }
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw Error(path.string() + ": cannot read file");
  return s.str();
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw Error(path.string() + ": cannot create folder: " + ec.message());
  }
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path.string() + ": cannot write file");
    out << text;
    out.flush();
    if (!out) throw Error(path.string() + ": cannot write file");
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path.string() + ": cannot write file");
  }
}

Order read_order_file(const std::filesystem::path& path) {
  const std::string source = path.string();
  return parse_order(parse_json_text(read_text_file(path), source), source);
}

namespace {
json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json types_json(TypeSet t, bool selector) {
  if (selector && t == TypeSet::any()) return json::array({"any"});
  json a = json::array();
  for (int k = 0; k < 4; ++k) {
    const auto h = static_cast<HandlingType>(k);
    if (t.contains(h)) a.push_back(std::string(to_string(h)));
  }
  return a;
}
}  // namespace

json order_to_json(const Order& order) {
  json j;
  j["format"] = "robopack.order/1";
  j["name"] = order.name;
  j["units"] = "m";
  j["mass_units"] = "kg";
  j["container"] = {{"size", vec(order.container.size)},
                    {"wall_thickness", order.container.wall_thickness}};
  if (order.container.max_payload > 0) j["container"]["max_payload"] = order.container.max_payload;
  j["items"] = json::array();
  for (const Item& it : order.items) {
    json ji = {{"id", it.id},
               {"name", it.name},
               {"size", vec(it.size)},
               {"mass", it.mass},
               {"types", types_json(it.types, false)}};
    if (it.orientations != OrientationSet::all()) {
      json os = json::array();
      for (Orientation o : kAllOrientations)
        if (it.orientations.contains(o)) os.push_back(std::string(to_string(o)));
      ji["orientations"] = os;
    }
    if (!it.graspable_from_top) ji["graspable_from_top"] = false;
    j["items"].push_back(ji);
  }
  j["rules"] = json::array();
  for (const Rule& r : order.rules) {
    json jr = {{"id", r.id},
               {"subject", types_json(r.subject, true)},
               {"relation", std::string(to_string(r.relation))},
               {"object", types_json(r.object, true)},
               {"penalty", r.penalty},
               {"hard", r.hard},
               {"margin", r.margin}};
    if (!r.description.empty()) jr["description"] = r.description;
    j["rules"].push_back(jr);
  }
  return j;
}

}  // namespace robopack::io
