#pragma once
/// @file
/// The HTML report: one self-contained page (no network, no server) holding the viewer's
/// script (three.js bundled, built from `viewer/` at build time and embedded in this
/// library) and a JSON data blob with the order, the plan and its metrics, and optionally a
/// trajectory file and a physics check. The data format is described in `docs/viewer.md`.
/// Library target: robopack::report (src/report/CMakeLists.txt).

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace robopack::io {

/// What goes into a report besides the order, the plan and its metrics.
struct ReportOptions {
  std::string title;  ///< Page title; empty: "robopack report: <order name>".
  std::string generator = "robopack 0.1.0";  ///< Who wrote the report, shown in the page.
  std::optional<nlohmann::json>
      trajectories;                      ///< Robot trajectories (motion's JSON), shown if given.
  std::optional<nlohmann::json> verify;  ///< Physics check (verify's JSON), shown if given.
  std::optional<nlohmann::json>
      robot;  ///< The arm's drawing and animation (robot_animation_json()).
};

/// The data blob the viewer reads ("format": "robopack.report/1"): "title", "generator",
/// "order" (order_to_json), "plan" (plan_to_json with its "metrics"), "metrics"
/// (metrics_to_json), and "trajectories" / "verify" / "robot" copied as given when present.
/// SI units.
/// Throws robopack::Error if the plan does not have one placement per order item.
nlohmann::json report_data(const Order& order, const Plan& plan, const arrange::Metrics& metrics,
                           const ReportOptions& options = {});

/// The HTML page holding `data` (as JSON in a `<script type="application/json"
/// id="robopack-data">` element) and `viewer_js` inlined. Text that could end a script
/// element early is escaped. Throws robopack::Error if `viewer_js` is empty.
std::string report_html(const nlohmann::json& data, std::string_view viewer_js);

/// `text` safe inside HTML element content and attribute values (& < > " escaped).
std::string html_escape(std::string_view text);

/// The viewer script embedded in this library at build time; empty when robopack was
/// built with ROBOPACK_BUILD_VIEWER=OFF.
std::string_view embedded_viewer_js();

/// The data blob back out of a page written by report_html() (for tests and tools).
/// Throws robopack::Error "<source>: ..." if the page holds no data element.
nlohmann::json report_data_from_html(std::string_view html, const std::string& source = "report");

/// Evaluate `plan` (arrange::evaluate) and write its report to `path` (atomically, parent
/// folders created), with the embedded viewer, or with `viewer_js` when it is not empty.
/// Throws robopack::Error if there is no viewer (built without it and none given).
void write_report(const std::filesystem::path& path, const Order& order, const Plan& plan,
                  const ReportOptions& options = {}, std::string_view viewer_js = {});

}  // namespace robopack::io
