#include "robopack/sim/scene.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <locale>
#include <sstream>
#include <string>

namespace robopack::sim {

std::array<float, 4> handling_colour(TypeSet types) {
  if (types.contains(HandlingType::Breakable)) return {0.86F, 0.26F, 0.24F, 1.0F};
  if (types.contains(HandlingType::Deformable)) return {0.30F, 0.70F, 0.36F, 1.0F};
  if (types.contains(HandlingType::Rigid)) return {0.28F, 0.45F, 0.82F, 1.0F};
  return {0.93F, 0.77F, 0.28F, 1.0F};
}

namespace {

/// Packed items in packing order: plan.sequence first, then packed items it misses.
std::vector<int> packing_order(const Order& order, const Plan& plan) {
  const int n = static_cast<int>(order.items.size());
  std::vector<char> seen(order.items.size(), 0);
  std::vector<int> seq;
  for (std::size_t s = 0; s < plan.sequence.size(); ++s) {
    const int i = plan.sequence[s];
    const std::string field = "plan.sequence[" + std::to_string(s) + "]";
    if (i < 0 || i >= n) throw Error(field + ": item index " + std::to_string(i) + " out of range [0, " + std::to_string(n) + ")");
    if (!plan.placements[i].packed) throw Error(field + ": item " + std::to_string(i) + " ('" + order.items[i].id + "') is not packed");
    if (seen[i]) throw Error(field + ": item " + std::to_string(i) + " ('" + order.items[i].id + "') listed twice");
    seen[i] = 1;
    seq.push_back(i);
  }
  for (int i = 0; i < n; ++i)
    if (plan.placements[i].packed && !seen[i]) seq.push_back(i);
  return seq;
}

/// Formats numbers for MJCF independently of the global locale.
class Xml {
 public:
  Xml() {
    out_.imbue(std::locale::classic());
    out_.precision(9);
  }
  std::ostringstream& out() { return out_; }
  Xml& operator<<(const std::string& s) { out_ << s; return *this; }
  Xml& operator<<(const char* s) { out_ << s; return *this; }
  Xml& operator<<(double v) { out_ << v; return *this; }
  Xml& operator<<(int v) { out_ << v; return *this; }
  Xml& operator<<(char v) { out_ << v; return *this; }
  Xml& operator<<(const Vec3& v) { out_ << v.x() << ' ' << v.y() << ' ' << v.z(); return *this; }
  Xml& operator<<(const std::array<float, 4>& c) {
    out_.precision(3);
    out_ << c[0] << ' ' << c[1] << ' ' << c[2] << ' ' << c[3];
    out_.precision(9);
    return *this;
  }

 private:
  std::ostringstream out_;
};

void box_geom(Xml& x, const std::string& name, const Vec3& centre, const Vec3& half,
              const std::array<float, 4>& rgba, double friction) {
  x << "      <geom name=\"" << name << "\" type=\"box\" pos=\"" << centre << "\" size=\"" << half
    << "\" rgba=\"" << rgba << "\" friction=\"" << friction << " 0.005 0.0001\" contype=\"1\" conaffinity=\"1\"/>\n";
}

}  // namespace

Scene build_scene(const Order& order, const Plan& plan, const VerifyOptions& options) {
  options.validate();
  if (plan.placements.size() != order.items.size())
    throw Error("plan.placements: " + std::to_string(plan.placements.size()) + " placements, the order has " +
                std::to_string(order.items.size()) + " items");
  const Vec3 inner = order.container.size;
  if (!(inner.minCoeff() > 0.0) || !inner.allFinite())
    throw Error("order.container.size: must be > 0 in every dimension");
  const double t = options.wall_thickness.value_or(order.container.wall_thickness);
  if (!(t > 0.0) || !std::isfinite(t))
    throw Error("wall_thickness: " + std::to_string(t) + " m, must be > 0");

  Scene scene;
  scene.container_size = inner;
  scene.wall_thickness = t;
  const std::vector<int> seq = packing_order(order, plan);
  for (std::size_t k = 0; k < seq.size(); ++k) {
    const int i = seq[k];
    const Placement& p = plan.placements[i];
    if (!p.position.allFinite())
      throw Error("plan.placements[" + std::to_string(i) + "].position: not finite");
    SceneItem item;
    item.order_index = i;
    item.body = "item_" + std::to_string(k);
    item.planned_position = p.position;
    item.size = plan.placed_size(order, i);
    // Parked far below the container, apart from each other; collisions are off there.
    item.park_position = Vec3(0.5 * static_cast<double>(k), 0.0, -10.0);
    item.rgba = handling_colour(order.items[i].types);
    scene.items.push_back(item);
  }

  const int n = static_cast<int>(scene.items.size());
  // mjData holds njmax x njmax matrices (2.2.2): room for about 24 contacts per item, no
  // more. Overflow is reported by verify() as a failed simulation.
  const int nconmax = 24 * (n + 2);
  const Vec3 c(0.5 * inner.x(), 0.5 * inner.y(), 0.5 * inner.z());
  const double extent = inner.norm();

  Xml x;
  x << "<mujoco model=\"robopack-verify\">\n"
    << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n"
    << "  <option timestep=\"" << options.timestep << "\" gravity=\"0 0 -9.81\" impratio=\"" << options.impratio
    << "\"/>\n"
    << "  <size nconmax=\"" << nconmax << "\" njmax=\"" << 4 * nconmax << "\"/>\n"
    << "  <visual>\n"
    << "    <global offwidth=\"" << options.render.width << "\" offheight=\"" << options.render.height << "\"/>\n"
    << "    <quality shadowsize=\"2048\" offsamples=\"4\"/>\n"
    << "    <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.45 0.45 0.45\" specular=\"0.05 0.05 0.05\"/>\n"
    << "  </visual>\n"
    << "  <statistic center=\"" << c << "\" extent=\"" << extent << "\"/>\n"
    << "  <asset>\n"
    << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.92 0.92 0.92\" rgb2=\"0.82 0.82 0.82\" width=\"256\" height=\"256\"/>\n"
    << "    <material name=\"ground\" texture=\"grid\" texrepeat=\"8 8\" reflectance=\"0\"/>\n"
    << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <light name=\"sun\" directional=\"true\" pos=\"" << Vec3(c.x(), c.y(), 3.0) << "\" dir=\"0.3 0.4 -1\" diffuse=\"0.5 0.5 0.5\" castshadow=\"true\"/>\n"
    // Visual only: no collisions with the ground, the container is held by its joints.
    << "    <geom name=\"ground\" type=\"plane\" pos=\"" << Vec3(c.x(), c.y(), -t - 0.001) << "\" size=\""
    << 4.0 * extent << ' ' << 4.0 * extent << " 0.1\" material=\"ground\" contype=\"0\" conaffinity=\"0\"/>\n"
    << "    <body name=\"container\" pos=\"0 0 0\">\n"
    << "      <joint name=\"container_x\" type=\"slide\" axis=\"1 0 0\" damping=\"0\"/>\n"
    << "      <joint name=\"container_y\" type=\"slide\" axis=\"0 1 0\" damping=\"0\"/>\n"
    << "      <inertial pos=\"" << Vec3(c.x(), c.y(), 0.0) << "\" mass=\"" << options.container_mass
    << "\" diaginertia=\"1 1 1\"/>\n";
  const std::array<float, 4> floor_rgba{0.76F, 0.62F, 0.45F, 1.0F};
  const std::array<float, 4> wall_rgba{0.76F, 0.62F, 0.45F, 0.35F};
  const double hw = 0.5 * inner.x() + t, hd = 0.5 * inner.y() + t, hz = 0.5 * (inner.z() + t);
  box_geom(x, "floor", Vec3(c.x(), c.y(), -0.5 * t), Vec3(hw, hd, 0.5 * t), floor_rgba, options.friction);
  box_geom(x, "wall_x0", Vec3(-0.5 * t, c.y(), hz - t), Vec3(0.5 * t, hd, hz), wall_rgba, options.friction);
  box_geom(x, "wall_x1", Vec3(inner.x() + 0.5 * t, c.y(), hz - t), Vec3(0.5 * t, hd, hz), wall_rgba, options.friction);
  box_geom(x, "wall_y0", Vec3(c.x(), -0.5 * t, hz - t), Vec3(0.5 * inner.x(), 0.5 * t, hz), wall_rgba, options.friction);
  box_geom(x, "wall_y1", Vec3(c.x(), inner.y() + 0.5 * t, hz - t), Vec3(0.5 * inner.x(), 0.5 * t, hz), wall_rgba, options.friction);
  x << "    </body>\n";
  for (const SceneItem& item : scene.items) {
    const Item& src = order.items[item.order_index];
    x << "    <body name=\"" << item.body << "\" pos=\"" << item.park_position << "\">\n"
      << "      <freejoint name=\"" << item.body << "_joint\"/>\n"
      << "      <geom name=\"" << item.body << "_geom\" type=\"box\" size=\"" << Vec3(0.5 * item.size)
      << "\" mass=\"" << src.mass << "\" rgba=\"" << item.rgba << "\" friction=\"" << options.friction
      << " 0.005 0.0001\" contype=\"0\" conaffinity=\"0\"/>\n"
      << "    </body>\n";
  }
  x << "  </worldbody>\n</mujoco>\n";
  scene.mjcf = x.out().str();
  return scene;
}

}  // namespace robopack::sim
