#include "robopack/sim/verify.hpp"

#include "mujoco_support.hpp"
#include "renderer.hpp"

#include "robopack/core/error.hpp"

#include <stb_image_write.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

namespace robopack::sim {

namespace {

using detail::DataPtr;
using detail::ModelPtr;

using ItemSlot = detail::ItemIds;

/// The run: a model, its data and the kinematic container state.
class Run {
 public:
  Run(const Scene& scene, const VerifyOptions& options)
      : scene_(scene), options_(options), model_(detail::load_model(scene.mjcf)), data_(mj_makeData(model_.get())) {
    const mjModel* m = model_.get();
    box_ = detail::container_ids(m);
    for (const SceneItem& item : scene.items) slots_.push_back(detail::item_ids(m, item.body));
    mj_forward(model_.get(), data_.get());
  }
  int phantom_contacts() const { return phantom_contacts_; }

  mjModel* model() { return model_.get(); }
  mjData* data() { return data_.get(); }
  std::int64_t steps() const { return steps_; }
  int released() const { return released_; }

  /// Release the next item at its planned pose plus the release gap, at rest.
  void release_next() {
    const int k = released_++;
    const ItemSlot& s = slots_[k];
    const Vec3 p = container_position() + scene_.items[k].planned_position + Vec3(0, 0, options_.release_gap);
    set_pose(s, p);
    model_->geom_contype[s.geom] = 1;
    model_->geom_conaffinity[s.geom] = 1;
  }

  /// One step, the container driven along the reference (position, velocity,
  /// acceleration) in the plane: its joints get the force of the reference acceleration
  /// plus a stiff PD correction (the items' reaction on the heavy container is small).
  void step(const Vec2& position, const Vec2& velocity, const Vec2& acceleration) {
    mjData* d = data_.get();
    for (std::size_t k = static_cast<std::size_t>(released_); k < slots_.size(); ++k)
      set_pose(slots_[k], scene_.items[k].park_position);
    detail::drive_container(d, box_, options_.container_mass, position.data(), velocity.data(), acceleration.data());
    mj_step1(model_.get(), d);
    phantom_contacts_ += detail::drop_phantom_contacts(model_.get(), d);
    mj_step2(model_.get(), d);
    ++steps_;
  }

  Vec3 container_position() const {
    const mjtNum* x = data_->xpos + 3 * box_.body;
    return {x[0], x[1], x[2]};
  }
  Vec3 item_position(int k) const {
    const mjtNum* x = data_->xpos + 3 * slots_[k].body;
    return Vec3(x[0], x[1], x[2]) - container_position();
  }
  /// Rotation angle of item k from the identity (its planned orientation) [rad].
  double item_rotation_angle(int k) const {
    const mjtNum* q = data_->qpos + slots_[k].qpos + 3;
    const double v = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return 2.0 * std::atan2(v, std::abs(q[0]));
  }
  /// Angle between item k's body z axis and the world z axis [rad].
  double item_tilt(int k) const {
    const double zz = data_->xmat[9 * slots_[k].body + 8];
    return std::acos(std::clamp(zz, -1.0, 1.0));
  }
  double item_speed(int k) const {
    const mjtNum* v = data_->qvel + slots_[k].dof;
    const Vec3 container_v(data_->qvel[box_.dof_x], data_->qvel[box_.dof_y], 0.0);
    return (Vec3(v[0], v[1], v[2]) - container_v).norm();
  }
  double item_angular_speed(int k) const {
    const mjtNum* v = data_->qvel + slots_[k].dof + 3;
    return Vec3(v[0], v[1], v[2]).norm();
  }
  bool released_at_rest() const {
    for (int k = 0; k < released_; ++k)
      if (item_speed(k) >= options_.rest_linear_speed || item_angular_speed(k) >= options_.rest_angular_speed)
        return false;
    return true;
  }
  bool unstable() const {
    return data_->warning[mjWARN_BADQACC].number > 0 || data_->warning[mjWARN_BADQPOS].number > 0 ||
           data_->warning[mjWARN_BADQVEL].number > 0 || data_->warning[mjWARN_CONTACTFULL].number > 0 ||
           data_->warning[mjWARN_CNSTRFULL].number > 0;
  }

 private:
  void set_pose(const ItemSlot& s, const Vec3& p) {
    mjData* d = data_.get();
    mjtNum* q = d->qpos + s.qpos;
    q[0] = p.x();
    q[1] = p.y();
    q[2] = p.z();
    q[3] = 1.0;
    q[4] = q[5] = q[6] = 0.0;
    for (int j = 0; j < 6; ++j) d->qvel[s.dof + j] = 0.0;
  }

  const Scene& scene_;
  const VerifyOptions& options_;
  ModelPtr model_;
  DataPtr data_;
  std::vector<ItemSlot> slots_;
  detail::ContainerIds box_;
  int released_ = 0;
  std::int64_t steps_ = 0;
  int phantom_contacts_ = 0;  // VerifyResult::phantom_contacts
};

/// Viewpoints of the final state, centred on the container wherever it is.
std::vector<detail::View> views(const Scene& scene, const Vec3& container_origin, bool all) {
  const Vec3 s = scene.container_size;
  const Vec3 lookat = container_origin + Vec3(0.5 * s.x(), 0.5 * s.y(), 0.35 * s.z());
  const double distance = 1.45 * s.norm();
  std::vector<detail::View> v;
  v.push_back({"iso", 225.0 - 180.0, -40.0, distance, lookat});
  if (!all) return v;
  v.push_back({"top", 90.0, -89.0, distance, lookat});
  v.push_back({"front", 90.0, -20.0, distance, lookat});
  v.push_back({"side", 0.0, -20.0, distance, lookat});
  v.push_back({"iso-back", 225.0, -40.0, distance, lookat});
  return v;
}

int steps_for(double duration, double dt) {
  return static_cast<int>(std::lround(duration / dt));
}

}  // namespace

void count_item_totals(VerifyResult& result) {
  result.items_within_tolerance = result.items_settled_within_tolerance = result.toppled_items =
      result.items_not_at_rest = 0;
  result.max_displacement = result.max_tilt = 0.0;
  for (const ItemCheck& c : result.items) {
    result.items_within_tolerance += c.within_tolerance ? 1 : 0;
    result.items_settled_within_tolerance += c.settled_within_tolerance ? 1 : 0;
    result.toppled_items += c.toppled ? 1 : 0;
    result.items_not_at_rest += c.at_rest ? 0 : 1;
    result.max_displacement = std::max(result.max_displacement, c.position_error);
    result.max_tilt = std::max(result.max_tilt, c.tilt);
  }
}

VerifyResult verify(const Order& order, const Plan& plan, const VerifyOptions& options, std::vector<Image>* images,
                    const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (options.render.enabled() && images == nullptr)
    throw Error("verify: render options enabled but no image list given");
  const Scene scene = build_scene(order, plan, options);  // validates options and plan
  verify_steps(scene.items.size(), options);              // a bounded amount of work
  const auto report = [&](std::string_view stage, int done, int total) {
    if (progress) progress(stage, done, total);
  };

  detail::MujocoScope mujoco;  // MuJoCo errors throw robopack::Error from here on
  Run run(scene, options);
  std::optional<detail::Renderer> renderer;
  if (options.render.enabled()) renderer.emplace(run.model(), options.render.width, options.render.height);

  const double dt = options.timestep;
  const int n = static_cast<int>(scene.items.size());
  const Vec2 rest = Vec2::Zero();
  VerifyResult result;
  result.items.resize(scene.items.size());

  // 1. Place the items one at a time; each is released and left to settle.
  const int min_steps = steps_for(options.settle_min_time, dt);
  const int max_steps = std::max(min_steps, steps_for(options.settle_max_time, dt));
  for (int k = 0; k < n; ++k) {
    run.release_next();
    for (int s = 0; s < max_steps; ++s) {
      run.step(rest, rest, rest);
      if (s + 1 >= min_steps && run.released_at_rest()) break;
    }
    report("place", k + 1, n);
    if (options.render.per_step) {
      char name[32];
      std::snprintf(name, sizeof name, "step-%02d", k + 1);
      auto v = views(scene, run.container_position(), false).front();
      v.name = name;
      images->push_back(renderer->render(run.model(), run.data(), v));
    }
  }
  for (int k = 0; k < n; ++k) {
    ItemCheck& c = result.items[k];
    c.settled_position_error = (run.item_position(k) - scene.items[k].planned_position).norm();
    c.settled_orientation_error = run.item_rotation_angle(k);
    c.settled_within_tolerance = c.settled_position_error <= options.position_tolerance &&
                                 c.settled_orientation_error <= options.orientation_tolerance;
  }

  // 2. Transport: the container follows the piecewise-constant acceleration profile, an
  // exact discrete integration so that it ends at rest.
  Vec2 x = Vec2::Zero(), v = Vec2::Zero();
  const int phases = static_cast<int>(options.transport.size());
  for (int p = 0; p < phases; ++p) {
    const TransportPhase& phase = options.transport[p];
    const int steps = std::max(1, steps_for(phase.duration, dt));
    // The same velocity change as asked, over a whole number of steps.
    const Vec2 a = phase.acceleration * (phase.duration / (steps * dt));
    for (int s = 0; s < steps; ++s) {
      run.step(x, v, a);  // the reference at the start of the step
      x += v * dt + 0.5 * a * dt * dt;
      v += a * dt;
    }
    report("transport", p + 1, phases);
  }
  v = Vec2::Zero();
  // Settle: at least final_settle_time, then until at rest, at most settle_max_time more.
  const int final_steps = steps_for(options.final_settle_time, dt);
  for (int s = 0; s < final_steps + max_steps; ++s) {
    run.step(x, v, rest);
    if (s + 1 >= final_steps && run.released_at_rest()) break;
  }
  mj_forward(run.model(), run.data());

  // 3. Compare with the plan.
  for (int k = 0; k < n; ++k) {
    ItemCheck& c = result.items[k];
    const SceneItem& item = scene.items[k];
    c.order_index = item.order_index;
    c.id = order.items[item.order_index].id;
    c.planned_position = item.planned_position;
    c.final_position = run.item_position(k);
    c.position_error = (c.final_position - c.planned_position).norm();
    c.orientation_error = run.item_rotation_angle(k);
    c.tilt = run.item_tilt(k);
    c.final_speed = run.item_speed(k);
    c.final_angular_speed = run.item_angular_speed(k);
    c.at_rest = c.final_speed < options.rest_linear_speed && c.final_angular_speed < options.rest_angular_speed;
    c.toppled = c.tilt > options.topple_tilt;
    c.within_tolerance = c.position_error <= options.position_tolerance && c.orientation_error <= options.orientation_tolerance;
  }
  count_item_totals(result);
  result.items_checked = n;
  result.simulation_ok = !run.unstable();
  result.stable = result.simulation_ok && result.toppled_items == 0 && result.items_not_at_rest == 0 &&
                  result.max_displacement <= options.stable_displacement;
  result.steps = run.steps();
  result.phantom_contacts = run.phantom_contacts();
  result.simulated_time = static_cast<double>(run.steps()) * dt;
  char msg[200];
  if (!result.simulation_ok)
    std::snprintf(msg, sizeof msg, "FAILED: the simulation diverged or ran out of contact memory (MuJoCo warnings)");
  else
    std::snprintf(msg, sizeof msg, "%s: %d of %d items within tolerance, %d toppled, %d not at rest, max displacement %.1f mm",
                  result.stable ? "stable" : "UNSTABLE", result.items_within_tolerance, n, result.toppled_items,
                  result.items_not_at_rest, 1000.0 * result.max_displacement);
  result.message = msg;

  // 4. Pictures of the final state.
  if (options.render.final_views) {
    const auto vs = views(scene, run.container_position(), true);
    for (std::size_t i = 0; i < vs.size(); ++i) {
      auto view = vs[i];
      view.name = "final-" + view.name;
      images->push_back(renderer->render(run.model(), run.data(), view));
      report("render", static_cast<int>(i + 1), static_cast<int>(vs.size()));
    }
  }
  result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void write_png(const std::string& path, const Image& image) {
  const std::size_t expected = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3;
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != expected)
    throw Error("write_png: image '" + image.name + "' has inconsistent size");
  if (stbi_write_png(path.c_str(), image.width, image.height, 3, image.rgb.data(), image.width * 3) == 0)
    throw Error("write_png: cannot write '" + path + "'");
}

}  // namespace robopack::sim
