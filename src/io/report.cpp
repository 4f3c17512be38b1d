#include "robopack/io/report.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"

#include <cstddef>
#include <string>

namespace robopack::io {

namespace detail {
// Defined in the generated viewer_bundle.cpp (src/report/CMakeLists.txt).
extern const char* const kViewerJs;
extern const std::size_t kViewerJsSize;
}  // namespace detail

namespace {

constexpr std::string_view kDataOpen = R"(<script type="application/json" id="robopack-data">)";

/// `text` with every '<' written "\u003c" (for JSON text, where '<' occurs only in strings).
std::string escape_json_lt(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 64);
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

/// `text` with every "</script" (in any letter case) written "<\/script", keeping its case.
std::string escape_script_ends(std::string_view text) {
  constexpr std::string_view tag = "script";
  auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
  std::string out;
  out.reserve(text.size() + 64);
  for (std::size_t i = 0; i < text.size(); ++i) {
    bool match = text[i] == '<' && i + 2 + tag.size() <= text.size() && text[i + 1] == '/';
    for (std::size_t k = 0; match && k < tag.size(); ++k) match = lower(text[i + 2 + k]) == tag[k];
    out += text[i];
    if (match) out += '\\';
  }
  return out;
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

nlohmann::json report_data(const Order& order, const Plan& plan, const arrange::Metrics& metrics,
                           const ReportOptions& options) {
  nlohmann::json j;
  j["format"] = "robopack.report/1";
  j["title"] = options.title.empty() ? "robopack report: " + order.name : options.title;
  j["generator"] = options.generator;
  j["order"] = order_to_json(order);
  j["plan"] = plan_to_json(order, plan, &metrics);
  j["metrics"] = j["plan"]["metrics"];
  if (options.trajectories) j["trajectories"] = *options.trajectories;
  if (options.verify) j["verify"] = *options.verify;
  if (options.robot) j["robot"] = *options.robot;
  return j;
}

std::string report_html(const nlohmann::json& data, std::string_view viewer_js) {
  if (viewer_js.empty())
    throw Error("report_html: viewer_js is empty (no viewer script to inline)");
  // '<' occurs in JSON only inside strings, where \u003c means the same: nothing in the
  // data can then close the script element. The script gets "</script" escaped as
  // "<\/script", which means the same inside the strings and regular expressions where
  // it can occur in JavaScript.
  const std::string json =
      escape_json_lt(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  const std::string script = escape_script_ends(viewer_js);
  const std::string title = data.contains("title") && data["title"].is_string()
                                ? data["title"].get<std::string>()
                                : std::string("robopack report");
  std::string html;
  html.reserve(json.size() + script.size() + 1024);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"robopack report\">\n";
  html += "<title>" + html_escape(title) + "</title>\n</head>\n<body>\n";
  html += "<noscript>This report needs JavaScript to show its 3D view and tables.</noscript>\n";
  html += kDataOpen;
  html += json;
  html += "</script>\n<script>\n";
  html += script;
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

std::string_view embedded_viewer_js() { return {detail::kViewerJs, detail::kViewerJsSize}; }

nlohmann::json report_data_from_html(std::string_view html, const std::string& source) {
  const std::size_t open = html.find(kDataOpen);
  if (open == std::string_view::npos)
    throw Error(source + ": no robopack-data script element in the page");
  const std::size_t begin = open + kDataOpen.size();
  const std::size_t end = html.find("</script>", begin);
  if (end == std::string_view::npos)
    throw Error(source + ": the robopack-data element is not closed");
  return parse_json_text(std::string(html.substr(begin, end - begin)), source + ": robopack-data");
}

void write_report(const std::filesystem::path& path, const Order& order, const Plan& plan,
                  const ReportOptions& options, std::string_view viewer_js) {
  const std::string_view js = viewer_js.empty() ? embedded_viewer_js() : viewer_js;
  if (js.empty())
    throw Error(
        "report: this robopack was built without the viewer (ROBOPACK_BUILD_VIEWER=OFF); "
        "build it with Node.js and npm, or pass the viewer script (viewer/dist/viewer.js)");
  const arrange::Metrics metrics = arrange::evaluate(order, plan);
  write_text_file(path, report_html(report_data(order, plan, metrics, options), js));
}

}  // namespace robopack::io
