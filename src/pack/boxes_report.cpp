// boxes_report_html(): the page of a split run, linking each box's own report.
#include "robopack/io/report.hpp"
#include "robopack/pack/boxes.hpp"

#include <cstdio>
#include <string>

namespace robopack::pack {

namespace {

std::string mm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", 1000.0 * metres);
  return buf;
}

std::string item_list(const Order& order, const std::vector<int>& index) {
  std::string out;
  for (const int g : index) {
    const Item& it = order.items[static_cast<std::size_t>(g)];
    if (!out.empty()) out += ", ";
    out += io::html_escape(it.id);
    if (!it.name.empty() && it.name != it.id) out += " (" + io::html_escape(it.name) + ")";
  }
  return out;
}

constexpr const char* kStyle =
    "body{font-family:system-ui,sans-serif;margin:2em;color:#222}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.4em .6em;vertical-align:top;text-align:left}"
    "img{max-width:320px;display:block}.ok{color:#176f2c}.partial{color:#8a5a00}.failed{color:#b00020}";

}  // namespace

std::string boxes_report_html(const Order& order, const BoxesResult& r) {
  const std::string title = "robopack: " + order.name + " in " + std::to_string(r.boxes.size()) +
                            (r.boxes.size() == 1 ? " box" : " boxes");
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"generator\" content=\"robopack report\">\n";
  h += "<title>" + io::html_escape(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  h += "<h1>" + io::html_escape(title) + "</h1>\n";
  const std::string status(to_string(r.status));
  h += "<p class=\"" + status + "\">" + io::html_escape(r.summary()) + "</p>\n";
  h += "<table>\n<tr><th>box</th><th>size [mm]</th><th>items</th><th>status</th><th>picture</th></tr>\n";
  for (std::size_t k = 0; k < r.boxes.size(); ++k) {
    const PackResult& b = r.boxes[k];
    const std::string folder = box_folder(k);
    const Vec3 size = b.order.container.size;
    const std::string bs(to_string(b.status));
    h += "<tr><td>";
    h += b.report_html ? "<a href=\"" + folder + "/report.html\">" + folder + "</a>" : folder;
    h += "</td><td>" + mm(size.x()) + " &times; " + mm(size.y()) + " &times; " + mm(size.z()) + "</td>";
    h += "<td>" + item_list(order, r.item_index[k]) + "</td>";
    h += "<td class=\"" + bs + "\">" + io::html_escape(b.summary()) + "</td><td>";
    if (!b.pictures.empty()) {
      const std::string src = folder + "/pictures/" + b.pictures.front().name + ".png";
      h += "<img src=\"" + io::html_escape(src) + "\" alt=\"" + folder + "\">";
    }
    h += "</td></tr>\n";
  }
  h += "</table>\n";
  if (!r.unpacked.empty()) {
    h += "<h2>Not packed</h2>\n<ul>\n";
    for (std::size_t i = 0; i < r.unpacked.size(); ++i) {
      h += "<li>" + item_list(order, {r.unpacked[i]});
      if (i < r.unpacked_reasons.size()) h += ": " + io::html_escape(r.unpacked_reasons[i]);
      h += "</li>\n";
    }
    h += "</ul>\n";
  }
  h += "<p>Each box's folder is a run folder of its own: its order.json, plan.json and report.</p>\n";
  h += "</body>\n</html>\n";
  return h;
}

}  // namespace robopack::pack
