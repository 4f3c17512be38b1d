#include "robopack/io/plan_json.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace robopack::io {

namespace {

/// printf-style formatting into a std::string.
template <typename... Args>
std::string fmt(const char* format, Args... args) {
  const int n = std::snprintf(nullptr, 0, format, args...);
  std::string s(static_cast<std::size_t>(std::max(n, 0)), '\0');
  std::snprintf(s.data(), s.size() + 1, format, args...);
  return s;
}

/// One aligned line: "  label [unit]   value".
void line(std::string& out, const std::string& label, const std::string& unit,
          const std::string& value) {
  std::string head = "  " + label;
  if (!unit.empty()) head += " [" + unit + "]";
  if (head.size() < 40) head.resize(40, ' ');
  out += head + " " + value + "\n";
}

std::string item_id(const Order& order, int i) {
  return i >= 0 && i < static_cast<int>(order.items.size()) ? order.items[i].id : "?";
}

/// "yes", or "no: " and why (Metrics::valid() with its defaults).
std::string validity(const Order& order, const arrange::Metrics& m) {
  if (m.valid(order)) return "yes";
  std::vector<std::string> why;
  if (m.overlap_volume > 1e-9) why.emplace_back("overlap");
  if (m.outside_volume > 1e-9) why.emplace_back("outside the container");
  if (m.unstable_items > 0) why.push_back(fmt("%d unstable", m.unstable_items));
  for (const rules::Violation& v : m.violations)
    if (v.rule >= 0 && v.rule < static_cast<int>(order.rules.size()) && order.rules[v.rule].hard) {
      why.emplace_back("hard rule broken");
      break;
    }
  std::string s = "no:";
  for (std::size_t k = 0; k < why.size(); ++k) s += (k ? ", " : " ") + why[k];
  return s;
}

}  // namespace

std::string metrics_table(const Order& order, const arrange::Metrics& m) {
  std::string out;
  out +=
      "Metrics" + (order.name.empty() ? std::string() : " of order \"" + order.name + "\"") + "\n";

  // robopack's precise measures.
  line(out, "items packed", "", fmt("%d of %d", m.items_packed, m.items_total));
  line(out, "overlap volume", "m^3", fmt("%.6g", m.overlap_volume));
  line(out, "volume outside the container", "m^3", fmt("%.6g", m.outside_volume));
  line(out, "unsupported area (union)", "m^2", fmt("%.6f", m.unsupported_area));
  line(out, "unsupported area (paper)", "m^2", fmt("%.6f", m.paper_unsupported_area));
  line(out, "min support ratio", "%", fmt("%.1f", 100.0 * m.min_support_ratio));
  line(out, "unstable items", "", fmt("%d", m.unstable_items));
  line(out, "rule violations (rule, item pairs)", "", fmt("%d", m.rule_violations));
  line(out, "centre of gravity", "m", fmt("(%.4f, %.4f, %.4f)", m.cog.x(), m.cog.y(), m.cog.z()));
  line(out, "COG height", "m", fmt("%.4f", m.cog_height));
  line(out, "COG horizontal offset", "m", fmt("%.4f", m.cog_offset));
  line(out, "utilization", "%", fmt("%.1f", 100.0 * m.utilization));
  line(out, "fill height", "m", fmt("%.4f", m.fill_height));
  line(out, "physically valid", "", validity(order, m));

  // The paper's terms.
  out += "The paper's objective\n";
  line(out, "V_overlap", "m^3", fmt("%.6g", m.paper.v_overlap));
  line(out, "d_COG", "m", fmt("%.6f", m.paper.d_cog));
  line(out, "S_contact", "m^2", fmt("%.6f", m.paper.s_contact));
  line(out, "C (rule penalties)", "", fmt("%g", m.paper.c));
  line(out, "F_overlap", "1/m^3", fmt("%.6g", m.paper.f_overlap));
  line(out, "F_COG", "1/m", fmt("%.6g", m.paper.f_cog));
  line(out, "F_contact", "1/m^2", fmt("%.6g", m.paper.f_contact));
  line(out, "F_type", "", fmt("%.6g", m.paper.f_type));
  line(out, "F", "", fmt("%.6g", m.paper.f));

  // Violations: "rule-id: item-id <- other-id".
  out += fmt("Rule violations (%zu)\n", m.violations.size());
  if (m.violations.empty()) out += "  none\n";
  for (const rules::Violation& v : m.violations) {
    const bool known = v.rule >= 0 && v.rule < static_cast<int>(order.rules.size());
    out += "  " + (known ? order.rules[v.rule].id : std::string("?")) + ": " +
           item_id(order, v.item) + " <- " + item_id(order, v.other) +
           (known && order.rules[v.rule].hard ? "  (hard)" : "") + "\n";
  }

  // Per packed item.
  std::size_t w = 4;
  for (const arrange::ItemMetrics& im : m.per_item) w = std::max(w, item_id(order, im.item).size());
  const int iw = static_cast<int>(w);
  out += "Items\n";
  out += fmt("  %-*s %9s %7s  %s\n", iw, "item", "support", "stable", "resting on");
  for (const arrange::ItemMetrics& im : m.per_item) {
    std::string on = im.on_floor ? "floor" : "";
    for (int s : im.supporters) on += (on.empty() ? "" : ", ") + item_id(order, s);
    if (on.empty()) on = "nothing";
    out += fmt("  %-*s %8.1f%% %7s  %s\n", iw, item_id(order, im.item).c_str(),
               100.0 * im.support_ratio, im.stable ? "yes" : "NO", on.c_str());
  }
  return out;
}

}  // namespace robopack::io
