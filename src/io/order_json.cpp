#include "robopack/io/order_json.hpp"

#include "json_path.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/limits.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace robopack::io {

using detail::Node;
using nlohmann::json;

namespace {

namespace lim = limits;

/// A unit: its factor to SI and its name as written in the order.
struct Unit {
  double factor = 1.0;
  std::string name;
};

/// Length unit (factor to metres).
Unit length_unit(const Node& n) {
  const std::string u = n.string();
  if (u == "m") return {1.0, u};
  if (u == "cm") return {0.01, u};
  if (u == "mm") return {0.001, u};
  n.fail("unknown length unit '" + u + "' (use \"mm\", \"cm\" or \"m\")");
}

Unit mass_unit(const Node& n) {
  const std::string u = n.string();
  if (u == "kg") return {1.0, u};
  if (u == "g") return {0.001, u};
  n.fail("unknown mass unit '" + u + "' (use \"g\" or \"kg\")");
}

/// W, D, H converted to metres, each > 0 and then within [lo, hi] ("range" for the message).
Vec3 size3(const Node& n, const Unit& u, double lo, double hi, const std::string& range) {
  n.require_array();
  if (n.value().size() != 3) n.fail("must hold 3 numbers (W, D, H), got " + std::to_string(n.value().size()));
  Vec3 s;
  for (int k = 0; k < 3; ++k) {
    n.at(k).positive();
    s[k] = n.at(k).bounded(u.factor, lo, hi, u.name, range);
  }
  return s;
}

/// A type list: names of handling types; "any" (selectors only) means every type.
TypeSet type_list(const Node& n, bool selector) {
  n.require_array(lim::kMaxListEntries, "types");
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
  if (root.has("name")) order.name = root.member("name").string(lim::kMaxTextLength);
  // Units are never guessed: a shop order in millimetres read as metres would be a 350 m box.
  root.require_object();
  if (!root.has("units"))
    throw Error(source + ": units: missing: robopack never guesses units; say which unit every size is in, "
                         "e.g. \"units\": \"mm\" (mm, cm or m)");
  if (!root.has("mass_units"))
    throw Error(source + ": mass_units: missing: robopack never guesses units; say which unit every mass is in, "
                         "e.g. \"mass_units\": \"g\" (g or kg)");
  const Unit lu = length_unit(root.member("units"));
  const Unit mu = mass_unit(root.member("mass_units"));
  const double lf = lu.factor, mf = mu.factor;

  // Container.
  const Node c = root.member("container");
  c.allow_only({"size", "wall_thickness", "max_payload"});
  order.container.size = size3(c.member("size"), lu, lim::kMinContainerSide, lim::kMaxContainerSide, "1 cm and 20 m");
  if (c.has("wall_thickness")) {
    const Node w = c.member("wall_thickness");
    w.positive();
    order.container.wall_thickness = w.bounded(lf, 1e-9, lim::kMaxWallThickness, lu.name, "0 and 20 cm");
  }
  if (c.has("max_payload")) {
    const Node p = c.member("max_payload");
    p.non_negative();
    order.container.max_payload = p.bounded(mf, 0.0, lim::kMaxPayload, mu.name, "0 (no limit) and 20 t");
  }

  // Items, quantities expanded.
  const Node items = root.member("items");
  items.require_array(lim::kMaxItems, "items");
  if (items.value().empty()) items.fail("must list at least one item");
  double total_mass = 0.0;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < items.value().size(); ++i) {
    const Node n = items.at(i);
    n.allow_only({"id", "name", "size", "mass", "types", "orientations", "this_side_up", "quantity",
                  "graspable_from_top"});
    Item item;
    const Node idn = n.member("id");
    item.id = idn.string(lim::kMaxIdLength);
    if (item.id.empty()) idn.fail("must not be empty");
    item.name = n.has("name") ? n.member("name").string(lim::kMaxTextLength) : item.id;
    item.size = size3(n.member("size"), lu, lim::kMinItemSide, lim::kMaxContainerSide, "1 mm and 20 m");
    const Node mn = n.member("mass");
    mn.positive();
    item.mass = mn.bounded(mf, lim::kMinMass, lim::kMaxMass, mu.name, "0.1 g and 2 t");
    item.types = normalized_types(n.has("types") ? type_list(n.member("types"), false) : TypeSet{});
    if (n.has("orientations") && n.has("this_side_up"))
      n.member("this_side_up").fail("give either 'orientations' or 'this_side_up', not both");
    if (n.has("orientations")) {
      const Node os = n.member("orientations");
      os.require_array(lim::kMaxListEntries, "orientations");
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
    if (order.items.size() + static_cast<std::size_t>(quantity) > lim::kMaxItems)
      n.fail("the order would hold " + std::to_string(order.items.size() + static_cast<std::size_t>(quantity)) +
             " items with this quantity, more than the " + std::to_string(lim::kMaxItems) + " allowed");
    total_mass += static_cast<double>(quantity) * item.mass;
    for (long long q = 1; q <= quantity; ++q) {
      Item copy = item;
      if (quantity > 1) copy.id = item.id + "#" + std::to_string(q);
      if (!ids.insert(copy.id).second) idn.fail("duplicate id '" + copy.id + "'");
      order.items.push_back(std::move(copy));
    }
  }

  // max_payload: an order heavier than its container may carry is refused (docs/validation.md).
  if (order.container.max_payload > 0 && total_mass > order.container.max_payload * (1 + 1e-9))
    c.member("max_payload")
        .fail("the items weigh " + Node::format(total_mass / mf) + " " + mu.name + " together, more than the " +
              Node::format(order.container.max_payload / mf) + " " + mu.name + " the container may carry");

  // Rules: the paper's three unless the order lists its own (an empty list means none).
  if (!root.has("rules")) {
    order.rules = paper_rules();
  } else {
    const Node rules = root.member("rules");
    rules.require_array(lim::kMaxRules, "rules");
    std::set<std::string> rule_ids;
    for (std::size_t k = 0; k < rules.value().size(); ++k) {
      const Node n = rules.at(k);
      n.allow_only({"id", "description", "subject", "relation", "object", "penalty", "hard", "margin"});
      Rule r;
      const Node idn = n.member("id");
      r.id = idn.string(lim::kMaxIdLength);
      if (r.id.empty()) idn.fail("must not be empty");
      if (!rule_ids.insert(r.id).second) idn.fail("duplicate rule id '" + r.id + "'");
      if (n.has("description")) r.description = n.member("description").string(lim::kMaxTextLength);
      r.subject = type_list(n.member("subject"), true);
      const Node rel = n.member("relation");
      const auto relation = parse_relation(rel.string());
      if (!relation)
        rel.fail("unknown relation '" + rel.string() + "' (use on_top_of, under, above, below, around)");
      r.relation = *relation;
      r.object = type_list(n.member("object"), true);
      if (n.has("penalty")) {
        n.member("penalty").non_negative();
        r.penalty = n.member("penalty").bounded(1.0, 0.0, lim::kMaxPenalty, "", "0 and 1e6");
      } else {
        r.penalty = 1.0;
      }
      r.hard = n.has("hard") ? n.member("hard").boolean() : false;
      if (n.has("margin")) {
        n.member("margin").non_negative();
        r.margin = n.member("margin").bounded(lf, 0.0, lim::kMaxRuleMargin, lu.name, "0 and 1 m");
      }
      order.rules.push_back(std::move(r));
    }
  }
  return order;
}

namespace {

/// Refuses a key that appears twice in one object (nlohmann keeps the last silently): a
/// parser callback that tracks the path of the value being read.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(std::string source) : source_(std::move(source)) {}

  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    switch (event) {
      case E::object_start: frames_.push_back({false, 0, {}, {}}); break;
      case E::array_start: frames_.push_back({true, 0, {}, {}}); break;
      case E::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          throw Error(source_ + ": " + path() + ": duplicate key (a JSON object may name each field once)");
        break;
      }
      case E::object_end:
      case E::array_end:
        frames_.pop_back();
        element_done();
        break;
      case E::value: element_done(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    std::size_t count;  // Elements done (arrays).
    std::string key;    // The current key (objects).
    std::set<std::string> keys;
  };

  void element_done() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
  }

  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.array) p += "[" + std::to_string(f.count) + "]";
      else p += (p.empty() ? "" : ".") + f.key;
    }
    return p;
  }

  std::string source_;
  std::vector<Frame> frames_;
};

}  // namespace

namespace {

// The message for nlohmann's error 406 (`what`), with where the token first stands in `text`.
std::string number_out_of_range(const std::string& text, const std::string& what) {
  const auto a = what.find('\'');
  const auto b = a == std::string::npos ? a : what.find('\'', a + 1);
  if (b == std::string::npos) return "a number out of range: " + what;
  const std::string token = what.substr(a + 1, b - a - 1);
  std::string where;
  if (const auto at = token.empty() ? std::string::npos : text.find(token); at != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    const auto line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
    const auto col = at - (line_start == std::string::npos || at == 0 ? 0 : line_start + 1) + 1;
    where = " at line " + std::to_string(line) + ", column " + std::to_string(col);
  }
  return "number out of range" + where + ": " + token + " is beyond a double's range (about 1.8e308)";
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& source) {
  if (text.size() > limits::kMaxFileBytes)
    throw Error(source + ": " + std::to_string(text.size()) + " bytes, more than the " +
                std::to_string(limits::kMaxFileBytes) + " an input may hold");
  try {
    return json::parse(text, DuplicateKeyCheck(source));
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
  } catch (const json::out_of_range& e) {
    // A number beyond a double's range (nlohmann's error 406 names the token, not where).
    throw Error(source + ": " + number_out_of_range(text, e.what()));
  }
}

std::vector<NumberedLine> jsonl_lines(const std::string& text, const std::string& source) {
  std::vector<NumberedLine> lines;
  std::size_t number = 0, from = 0;
  while (from < text.size()) {
    std::size_t end = text.find('\n', from);
    if (end == std::string::npos) end = text.size();
    ++number;
    std::string line = text.substr(from, end - from);
    from = end + 1;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (lines.size() == limits::kMaxBatchLines)
      throw Error(source + ": more than " + std::to_string(limits::kMaxBatchLines) + " orders (one a line); split the file");
    lines.push_back({number, std::move(line)});
  }
  return lines;
}

std::string read_text_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path.string() + ": is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > limits::kMaxFileBytes)
    throw Error(path.string() + ": " + std::to_string(size) + " bytes, more than the " +
                std::to_string(limits::kMaxFileBytes) + " an input may hold");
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

void refuse_overwriting_inputs(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs,
                               const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (output.empty() || !fs::exists(output, ec)) return;
  for (const fs::path& in : inputs) {
    if (in.empty() || !fs::exists(in, ec)) continue;
    if (fs::equivalent(output, in, ec) && !ec)
      throw Error(what + " '" + output.string() + "' is the input file '" + in.string() +
                  "': refusing to overwrite it (name another output)");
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
