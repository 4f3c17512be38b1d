#pragma once
/// @file
/// The whole job over as few boxes as it takes (`robopack pack --max-boxes N`): when one box
/// does not take every item the cup can hold, the items are shared out box after box and the
/// whole job (pack::run) runs for each box's share.
///
///     BoxesResult r = run_boxes(order, options);  // options.max_boxes > 1
///     write_boxes_folder("out/big", order, options, r, "big.json");  // box-1/, box-2/, pack.json
///
/// With one box enough (or max_boxes 1) the result holds that one job, the same as pack::run's.

#include "robopack/core/order.hpp"
#include "robopack/core/status.hpp"
#include "robopack/pack/options.hpp"
#include "robopack/pack/result.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace robopack::pack {

/// The result of run_boxes().
struct BoxesResult {
  Status status = Status::failed;  ///< The worst of the boxes' statuses; at best partial while items are left out.
  bool interrupted = false;        ///< Callbacks::cancelled stopped the job (the boxes done so far are kept).
  bool split = false;              ///< The order was shared out (one box did not take every item).
  std::vector<PackResult> boxes;   ///< One whole job per box; each PackResult::order holds that box's items.
  std::vector<std::vector<int>> item_index;  ///< Per box, the index in the given order of each of its items.
  std::vector<int> unpacked;       ///< Items of the given order that no box holds, ascending.
  std::vector<std::string> unpacked_reasons;  ///< Per entry of `unpacked`: why no box holds it.
  int items_total = 0;             ///< Items of the given order.

  /// One line a person can read, e.g. "ok: 14 of 14 items packed in 2 boxes".
  std::string summary() const;
};

/// Whole job on `order` in at most options.max_boxes boxes. prepare() chooses the box (see
/// PackOptions::boxes); if robopack's planner, unscreened, packs every item the cup can hold in
/// it, that one job runs. Otherwise arrange::plan_multi() shares the items out over boxes of
/// that size (each as full as it goes) and pack::run() runs on each share, its progress lines
/// prefixed "box K of N: ". Throws robopack::Error on bad input.
BoxesResult run_boxes(const Order& order, const PackOptions& options, const Callbacks& callbacks = {});

/// pack.json of a split run ("robopack.boxes/1"): status, run, summary, the boxes (folder,
/// status, summary, item ids), the items no box holds and why, and the files.
nlohmann::json boxes_json(const Order& order, const PackOptions& options, const BoxesResult& result,
                          const std::string& order_source, const std::vector<std::string>& files = {});

/// The page of a split run, report.html beside box-1/, box-2/, ...: the order, the status, per
/// box its size, items, status, first picture and a link to its own report
/// (box-K/report.html), and the items no box holds with the reason. Plain HTML, no script.
std::string boxes_report_html(const Order& order, const BoxesResult& result);

/// The folder of box k (0-based) in a split run's folder: "box-1", "box-2", ...
std::string box_folder(std::size_t k);

/// Write the run folder of run_boxes(): when one job ran, write_run_folder(); when the order was
/// split, box-1/, box-2/, ... (each a run folder of its box), report.html (boxes_report_html(),
/// when the boxes have reports) and pack.json (boxes_json()), written whole or not at all as write_run_folder() writes. Returns the files written,
/// relative to `dir`.
std::vector<std::string> write_boxes_folder(const std::filesystem::path& dir, const Order& order,
                                            const PackOptions& options, const BoxesResult& result,
                                            const std::string& order_source);

}  // namespace robopack::pack
