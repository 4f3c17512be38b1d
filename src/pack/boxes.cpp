// run_boxes(): the whole job over as few boxes as it takes.
#include "robopack/pack/boxes.hpp"

#include "robopack/arrange/planner.hpp"
#include "robopack/pack/run.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

namespace robopack::pack {

namespace {

/// Whether one box of the prepared job takes every item the cup can hold: the box choice said
/// so, or robopack's planner (unscreened, the product's options) packs them all in it.
bool one_box_takes_all(const Setup& s) {
  if (s.box) return s.box->index >= 0;
  PlanOptions o = s.options.plan;
  o.progress = {};
  const Order& filtered = s.cup_filtered->order;
  return arrange::plan_robopack(filtered, planner_options(o, s.cup_filtered->cups)).packed_count() ==
         filtered.orientable_count();
}

/// `cb` with every progress line prefixed "box K of N: ".
Callbacks for_box(const Callbacks& cb, std::size_t k, std::size_t n) {
  Callbacks c = cb;
  if (cb.progress) {
    const std::string prefix = "box " + std::to_string(k + 1) + " of " + std::to_string(n) + ": ";
    c.progress = [progress = cb.progress, prefix](const Event& e) {
      Event shown = e;
      shown.text = prefix + e.text;
      progress(shown);
    };
  }
  return c;
}

/// Adds to `unpacked` the order indices (`index[i]` for the box's item i) of the items the
/// box's plan does not pack (all of them when it has no plan).
void add_unpacked(const PackResult& box, const std::vector<int>& index, std::vector<int>& unpacked) {
  const std::vector<Placement>& p = box.plan.placements;
  for (std::size_t i = 0; i < index.size(); ++i)
    if (p.size() != index.size() || !p[i].packed) unpacked.push_back(index[i]);
}

/// Why no box holds item `g` of the given order: its box's reason, else the cup filter's, else
/// that it fits no box of the job's size (or that its box did not run).
std::string unpacked_reason(const BoxesResult& r, const Setup& s, int g) {
  for (std::size_t k = 0; k < r.boxes.size(); ++k)
    for (std::size_t i = 0; i < r.item_index[k].size(); ++i)
      if (r.item_index[k][i] == g) {
        const std::vector<Placement>& p = r.boxes[k].plan.placements;
        const std::string why = i < p.size() ? p[i].reason : std::string();
        return why.empty() ? "box " + std::to_string(k + 1) + " did not pack it" : why;
      }
  const auto gi = static_cast<std::size_t>(g);
  if (s.cup_filtered && gi < s.cup_filtered->reasons.size() && !s.cup_filtered->reasons[gi].empty())
    return s.cup_filtered->reasons[gi];
  if (r.interrupted) return "not packed: the job was interrupted before its box";
  const Order& o = s.cup_filtered ? s.cup_filtered->order : s.order;
  if (fits_somehow(o.items[gi], o.container)) {
    if (static_cast<int>(r.boxes.size()) >= s.options.max_boxes)
      return "no room left in the " + std::to_string(r.boxes.size()) + " boxes allowed (max_boxes)";
    return "an empty box of the job's size took none of the items left, this one among them";
  }
  const Vec3 b = 1000.0 * o.container.size;
  std::ostringstream text;
  text << "it fits no box of the job's size (" << b.x() << " x " << b.y() << " x " << b.z()
       << " mm) in an allowed orientation";
  return text.str();
}

void finish(BoxesResult& r, const Setup& s) {
  r.status = r.boxes.empty() ? Status::failed : Status::ok;
  for (const PackResult& b : r.boxes) r.status = worst(r.status, b.status);
  if (!r.unpacked.empty()) r.status = worst(r.status, Status::partial);
  std::sort(r.unpacked.begin(), r.unpacked.end());
  r.unpacked_reasons.clear();
  for (const int g : r.unpacked) r.unpacked_reasons.push_back(unpacked_reason(r, s, g));
}

}  // namespace

BoxesResult run_boxes(const Order& order, const PackOptions& options, const Callbacks& callbacks) {
  const Setup s = prepare(order, options);
  BoxesResult r;
  r.items_total = static_cast<int>(order.items.size());
  if (options.max_boxes <= 1 || one_box_takes_all(s)) {
    r.boxes.push_back(run(s, callbacks));
    const PackResult& b = r.boxes.front();
    r.interrupted = b.interrupted;
    std::vector<int> all(order.items.size());
    std::iota(all.begin(), all.end(), 0);
    add_unpacked(b, all, r.unpacked);
    r.item_index.push_back(std::move(all));
    finish(r, s);
    return r;
  }
  // Share the items out over boxes of the job's size, then the whole job for each share.
  r.split = true;
  PlanOptions plan = options.plan;
  plan.progress = {};
  const arrange::MultiPlan shares = arrange::plan_multi(s.cup_filtered->order, planner_options(plan, s.cup_filtered->cups),
                                                              options.max_boxes);
  r.unpacked = shares.unpacked;
  PackOptions each = options;
  each.boxes.clear();
  each.max_boxes = 1;
  for (std::size_t k = 0; k < shares.orders.size(); ++k) {
    // Box k's share: the items its plan packed (plan_multi carries the others to the next box).
    Order share = shares.orders[k];
    share.items.clear();
    std::vector<int> items;
    for (std::size_t i = 0; i < shares.plans[k].placements.size(); ++i)
      if (shares.plans[k].placements[i].packed) {
        share.items.push_back(shares.orders[k].items[i]);
        items.push_back(shares.item_index[k][i]);
      }
    if (r.interrupted || (callbacks.cancelled && callbacks.cancelled())) {  // the boxes not run hold nothing
      r.interrupted = true;
      r.unpacked.insert(r.unpacked.end(), items.begin(), items.end());
      continue;
    }
    PackResult b = run(share, each, for_box(callbacks, k, shares.orders.size()));
    add_unpacked(b, items, r.unpacked);
    r.interrupted = b.interrupted;
    r.boxes.push_back(std::move(b));
    r.item_index.push_back(items);
  }
  finish(r, s);
  return r;
}

std::string box_folder(std::size_t k) { return "box-" + std::to_string(k + 1); }

std::string BoxesResult::summary() const {
  if (!split) return boxes.empty() ? std::string("failed: no job ran") : boxes.front().summary();
  std::ostringstream o;
  o << to_string(status) << (interrupted ? " (interrupted)" : "") << ": "
    << items_total - static_cast<int>(unpacked.size()) << " of " << items_total << " items packed in "
    << boxes.size() << " box" << (boxes.size() == 1 ? "" : "es");
  return o.str();
}

}  // namespace robopack::pack
