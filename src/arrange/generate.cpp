#include "robopack/arrange/generate.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace robopack::arrange {

void GeneratorOptions::validate() const {
  if (items < 1 || items > 200)
    throw Error("GeneratorOptions.items: " + std::to_string(items) + " must be in [1, 200]");
  if (!(min_fill > 0.0 && min_fill <= 1.0))
    throw Error("GeneratorOptions.min_fill: " + std::to_string(min_fill) + " must be in (0, 1]");
  if (!(max_fill >= min_fill && max_fill <= 1.0))
    throw Error("GeneratorOptions.max_fill: " + std::to_string(max_fill) + " must be in [min_fill, 1]");
  if (!(not_graspable_share >= 0.0 && not_graspable_share <= 1.0))
    throw Error("GeneratorOptions.not_graspable_share: " + std::to_string(not_graspable_share) +
                " must be in [0, 1]");
}

namespace {

/// A kind of retail product: its size ranges [mm] (W, D, H as listed), density [g/cm^3],
/// handling types and whether it must stay upright.
struct Product {
  const char* name;
  std::array<double, 6> size;  // w_lo, w_hi, d_lo, d_hi, h_lo, h_hi [mm]
  double density_lo, density_hi;
  bool rigid, deformable, breakable;
  bool upright;
  bool square;  // w == d (cans, bottles, jars).
};

// Sizes and densities of typical products, from supermarket and e-commerce shelves.
constexpr std::array<Product, 18> kCatalogue = {{
    {"Canned food", {65, 100, 0, 0, 80, 200}, 0.8, 1.2, true, false, false, true, true},
    {"Glass jar", {60, 95, 0, 0, 80, 180}, 0.6, 1.1, true, false, true, true, true},
    {"Coffee bottle", {70, 100, 0, 0, 150, 230}, 0.5, 0.9, true, false, false, true, true},
    {"Liquid detergent", {120, 170, 60, 100, 200, 300}, 0.6, 0.9, false, true, false, true, false},
    {"Powder pouch", {110, 170, 50, 90, 160, 250}, 0.3, 0.6, false, true, false, false, false},
    {"Snack bag", {130, 220, 40, 70, 180, 300}, 0.03, 0.08, false, true, true, false, false},
    {"Cookie box", {120, 220, 150, 260, 30, 60}, 0.15, 0.3, false, false, true, false, false},
    {"Cereal box", {180, 280, 50, 80, 250, 340}, 0.12, 0.25, false, false, false, false, false},
    {"Book", {130, 240, 180, 280, 15, 50}, 0.5, 0.8, true, false, false, false, false},
    {"Baby wipes", {170, 240, 90, 130, 50, 80}, 0.15, 0.3, false, false, false, false, false},
    {"Tissue box", {100, 130, 100, 130, 110, 140}, 0.08, 0.15, false, false, false, false, false},
    {"Cosmetics box", {40, 90, 30, 70, 90, 180}, 0.2, 0.5, false, false, false, false, false},
    {"Deodorant stick", {50, 70, 40, 60, 110, 160}, 0.4, 0.7, false, false, false, true, false},
    {"Electronics box", {90, 220, 70, 180, 40, 120}, 0.2, 0.5, false, false, false, false, false},
    {"Toy box", {150, 300, 100, 200, 80, 200}, 0.05, 0.15, false, false, false, false, false},
    {"T-shirt pack", {200, 300, 150, 250, 20, 50}, 0.15, 0.3, false, true, false, false, false},
    {"Eraser pack", {100, 150, 40, 70, 20, 40}, 0.1, 0.3, false, false, false, false, false},
    {"Wine glass box", {80, 110, 0, 0, 180, 240}, 0.1, 0.25, false, false, true, true, true},
}};

// Common shipping-box inner sizes [mm], smallest first by volume.
constexpr std::array<std::array<double, 3>, 10> kBoxes = {{
    {250, 200, 150}, {300, 200, 200}, {320, 270, 200}, {320, 270, 360}, {400, 300, 250},
    {400, 300, 350}, {500, 350, 300}, {500, 400, 400}, {600, 400, 400}, {600, 500, 500}}};

}  // namespace

Order generate_order(const GeneratorOptions& options) {
  options.validate();
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  Order order;
  order.name = "generated: " + std::to_string(options.items) + " items, seed " + std::to_string(options.seed);
  order.rules = paper_rules();
  double max_dim = 0;
  for (int k = 0; k < options.items; ++k) {
    const Product& pr = kCatalogue[static_cast<std::size_t>(u(rng) * kCatalogue.size()) % kCatalogue.size()];
    Item it;
    it.id = "item-" + std::to_string(k + 1);
    it.name = pr.name;
    const double w = std::round(uniform(pr.size[0], pr.size[1]));
    const double d = pr.square ? w : std::round(uniform(pr.size[2], pr.size[3]));
    const double h = std::round(uniform(pr.size[4], pr.size[5]));
    it.size = Vec3(w, d, h) * 1e-3;
    // Mass from the density, rounded to grams.
    it.mass = std::max(1.0, std::round(w * d * h * 1e-3 * uniform(pr.density_lo, pr.density_hi))) * 1e-3;
    TypeSet t;
    if (pr.rigid) t.insert(HandlingType::Rigid);
    if (pr.deformable) t.insert(HandlingType::Deformable);
    if (pr.breakable) t.insert(HandlingType::Breakable);
    it.types = normalized_types(t);
    if (pr.upright) it.orientations = OrientationSet::keeping_vertical(2);
    it.graspable_from_top = !(u(rng) < options.not_graspable_share);
    max_dim = std::max(max_dim, it.size.maxCoeff());
    order.items.push_back(std::move(it));
  }
  const double fill = uniform(options.min_fill, options.max_fill);
  Vec3 box(0.320, 0.270, 0.360);
  if (!options.paper_box) {
    bool chosen = false;
    for (const auto& b : kBoxes) {
      const Vec3 s = Vec3(b[0], b[1], b[2]) * 1e-3;
      bool all_fit = true;
      for (const Item& it : order.items) all_fit = all_fit && fits_somehow(it, Container{s});
      if (all_fit && order.items_volume() <= fill * s.prod()) {
        box = s;
        chosen = true;
        break;
      }
    }
    if (!chosen) box = Vec3(kBoxes.back()[0], kBoxes.back()[1], kBoxes.back()[2]) * 1e-3;
  }
  order.container.size = box;
  return order;
}

Order paper_order() {
  Order order;
  order.name = "paper: the 11 items of Tanaka et al.'s packing experiment";
  order.container.size = Vec3(0.320, 0.270, 0.360);
  order.rules = paper_rules();
  auto add = [&](const char* id, const char* name, double w, double d, double h, double grams,
                 std::initializer_list<HandlingType> types) {
    Item it;
    it.id = id;
    it.name = name;
    it.size = Vec3(w, d, h) * 1e-3;
    it.mass = grams * 1e-3;
    TypeSet t;
    for (HandlingType ty : types) t.insert(ty);
    it.types = normalized_types(t);
    order.items.push_back(std::move(it));
  };
  using enum HandlingType;
  add("canned-food", "Canned food", 77, 77, 196, 681, {Rigid});
  add("coffee-bottle", "Coffee bottle", 90, 90, 175, 570, {Rigid});
  add("liquid-detergent", "Liquid detergent", 155, 80, 235, 784, {Deformable});
  add("powder-pouch", "Powder pouch", 140, 70, 200, 485, {Deformable});
  add("snack-a", "Snack A", 150, 240, 42, 181, {Breakable});
  add("snack-b", "Snack B", 170, 52, 250, 138, {Breakable, Deformable});
  add("baby-wipes", "Baby wipes", 230, 115, 65, 373, {});
  add("expo-eraser", "Expo eraser", 135, 55, 35, 20, {Other});
  add("ball-container", "Ball container", 80, 80, 220, 220, {Other});
  add("speed-stick", "Speed Stick", 65, 60, 144, 272, {Other});
  add("tissue-box", "Tissue box", 110, 110, 130, 168, {Other});
  return order;
}

std::vector<Order> simulation_orders(std::uint64_t seed) {
  std::vector<Order> out;
  const std::array<HandlingType, 4> types = {HandlingType::Rigid, HandlingType::Deformable,
                                             HandlingType::Breakable, HandlingType::Other};
  auto base = [](const std::string& name) {
    Order o;
    o.name = name;
    o.container.size = Vec3(0.320, 0.270, 0.360);
    o.rules = paper_rules();
    return o;
  };
  auto item = [](int k, const Vec3& size, TypeSet t) {
    Item it;
    it.id = "item-" + std::to_string(k + 1);
    it.name = "Box " + std::to_string(k + 1);
    it.size = size;
    it.mass = 1.0;
    it.types = normalized_types(t);
    return it;
  };
  const Vec3 same(0.100, 0.100, 0.150);
  for (HandlingType t : types) {
    Order o = base("sim-1-all-" + std::string(to_string(t)));
    for (int k = 0; k < 8; ++k) o.items.push_back(item(k, same, TypeSet::of(t)));
    out.push_back(std::move(o));
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.060, 0.160);
  for (HandlingType t : types) {
    Order o = base("sim-2-sizes-" + std::string(to_string(t)));
    for (int k = 0; k < 8; ++k) {
      Vec3 s;
      for (int a = 0; a < 3; ++a) s[a] = std::round(u(rng) * 1e3) * 1e-3;
      o.items.push_back(item(k, s, TypeSet::of(t)));
    }
    out.push_back(std::move(o));
  }
  Order o = base("sim-3-mixed");
  for (int k = 0; k < 8; ++k) {
    TypeSet t;
    if (k < 2) t = TypeSet::of(HandlingType::Rigid);
    else if (k < 4) t = TypeSet::of(HandlingType::Deformable);
    else if (k == 4) {
      t = TypeSet::of(HandlingType::Deformable);
      t.insert(HandlingType::Breakable);
    } else t = TypeSet::of(HandlingType::Other);
    o.items.push_back(item(k, same, t));
  }
  out.push_back(std::move(o));
  return out;
}

std::vector<Order> parse_br_text(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  auto read = [&](const std::string& what) {
    long long v = 0;
    if (!(in >> v)) throw Error(source + ": " + what + ": missing or not an integer");
    return v;
  };
  const long long problems = read("number of problems");
  if (problems < 1 || problems > 100000)
    throw Error(source + ": number of problems: " + std::to_string(problems) + " out of range");
  std::vector<Order> out;
  for (long long p = 0; p < problems; ++p) {
    const std::string where = "problem " + std::to_string(p + 1);
    const long long id = read(where + ": number");
    read(where + ": seed");
    Order o;
    o.name = "BR problem " + std::to_string(id);
    Vec3 c;
    for (int a = 0; a < 3; ++a) {
      const long long v = read(where + ": container size");
      if (v <= 0) throw Error(source + ": " + where + ": container size: " + std::to_string(v) + " must be > 0");
      c[a] = static_cast<double>(v) * 0.01;
    }
    o.container.size = c;
    const long long types = read(where + ": number of box types");
    if (types < 1 || types > 1000)
      throw Error(source + ": " + where + ": number of box types: " + std::to_string(types) + " out of range");
    for (long long t = 0; t < types; ++t) {
      const std::string tw = where + ": box type " + std::to_string(t + 1);
      read(tw + ": id");
      Vec3 s;
      std::array<bool, 3> vertical{};
      for (int a = 0; a < 3; ++a) {
        const long long len = read(tw + ": dimension");
        const long long flag = read(tw + ": vertical flag");
        if (len <= 0) throw Error(source + ": " + tw + ": dimension " + std::to_string(len) + " must be > 0");
        if (flag != 0 && flag != 1)
          throw Error(source + ": " + tw + ": vertical flag " + std::to_string(flag) + " must be 0 or 1");
        s[a] = static_cast<double>(len) * 0.01;
        vertical[a] = flag == 1;
      }
      const long long q = read(tw + ": quantity");
      if (q < 0 || q > 10000) throw Error(source + ": " + tw + ": quantity " + std::to_string(q) + " out of range");
      OrientationSet os = OrientationSet::none();
      for (int a = 0; a < 3; ++a)
        if (vertical[a]) os.bits = static_cast<std::uint8_t>(os.bits | OrientationSet::keeping_vertical(a).bits);
      if (os.empty()) throw Error(source + ": " + tw + ": no dimension may stand vertical");
      for (long long k = 0; k < q; ++k) {
        Item it;
        it.id = "t" + std::to_string(t + 1) + "-" + std::to_string(k + 1);
        it.name = "box type " + std::to_string(t + 1);
        it.size = s;
        it.mass = 1.0;
        it.orientations = os;
        o.items.push_back(std::move(it));
      }
    }
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<Order> read_br_file(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw Error(path.string() + ": cannot be read");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_br_text(ss.str(), path.filename().string());
}

}  // namespace robopack::arrange
