// MuJoCo 2.2.2's box-box phantom contacts (google-deepmind/mujoco#3476) and
// detail::drop_phantom_contacts(): a box resting on a table with an edge nearly flush with the
// table's edge gets, beside its true contacts, contacts as deep as it is long, and is thrown.
// The pose is the one of the 100-order study's order 43 with noise (a 193 x 292 x 61 mm snack
// bag of 125 g on the 300 x 300 mm pick table, yawed 1.18°, 0.3 mm inside the table's -y edge).
#include "mujoco_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace robopack::sim::detail {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string scene(double x, double y, double yaw, double z = 0.18012910846009667) {
  return "<mujoco><option timestep='0.002' gravity='0 0 -9.81' impratio='10'/><worldbody>"
         "<geom name='table' type='box' pos='-0.4 0.685 -0.1' size='0.15 0.15 0.25' friction='0.5 0.005 0.0001'/>"
         "<body name='bag' pos='" +
         num(x) + " " + num(y) + " " + num(z) + "' quat='" + num(std::cos(0.5 * yaw)) +
         " 0 0 " + num(std::sin(0.5 * yaw)) +
         "'><freejoint/><geom name='bag' type='box' size='0.095610197597659916 0.14605808210556673 0.030132524272867802' "
         "mass='0.125' friction='0.5 0.005 0.0001'/></body></worldbody></mujoco>";
}

struct BagRun {
  double moved = 0.0;    // largest distance of the bag from where it started [m]
  int dropped = 0;       // contacts drop_phantom_contacts() took out
  double deepest = 0.0;  // deepest contact the collider returned [m] (> 0: penetration)
  double final_z = 0.0;  // the bag's centre height at the end [m]
};

// `steps` steps of 2 ms (one simulated second by default), the contacts filtered or not.
BagRun simulate(const std::string& mjcf, bool filter, int steps = 500) {
  MujocoScope scope;
  ModelPtr m = load_model(mjcf);
  DataPtr d(mj_makeData(m.get()));
  const int body = object_id(m.get(), mjOBJ_BODY, "bag");
  mj_forward(m.get(), d.get());
  const double x0 = d->xpos[3 * body], y0 = d->xpos[3 * body + 1], z0 = d->xpos[3 * body + 2];
  BagRun r;
  for (int k = 0; k < steps; ++k) {
    mj_step1(m.get(), d.get());
    for (int i = 0; i < d->ncon; ++i) r.deepest = std::max(r.deepest, -d->contact[i].dist);
    if (filter) r.dropped += drop_phantom_contacts(m.get(), d.get());
    mj_step2(m.get(), d.get());
    const double dx = d->xpos[3 * body] - x0, dy = d->xpos[3 * body + 1] - y0, dz = d->xpos[3 * body + 2] - z0;
    r.moved = std::max(r.moved, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  r.final_z = d->xpos[3 * body + 2];
  return r;
}

TEST(PhantomContacts, TheFlushEdgePoseGetsADeepPhantomThatThrowsTheBox) {
  const std::string mjcf = scene(-0.40231060117411072, 0.68371325954321471, 0.02055508520029427);
  const BagRun plain = simulate(mjcf, false);
  // MuJoCo 2.2.2 (Debian 12): if this fails, the collider no longer makes the phantom here
  // and the filter below is not exercised by this pose.
  EXPECT_GT(plain.deepest, 0.05) << "no phantom contact at the study's pose";
  // Kicked up off its rest (1.3 mm here, at 0.13 m/s, by the one 55 mm phantom of the first
  // step; in the study's full scene four of them, up to 311 mm deep, threw it 80 mm up).
  EXPECT_GT(plain.moved, 0.0008);
  const BagRun filtered = simulate(mjcf, true);
  EXPECT_GT(filtered.dropped, 0);
  EXPECT_LT(filtered.moved, 0.0001) << filtered.moved;  // stays where it rests
}

TEST(PhantomContacts, TrueContactsAreKept) {
  // The same bag in the middle of the table, not yawed: no edge near the table's; it rests on
  // its true contacts, none is taken out, and it neither sinks nor moves.
  const BagRun r = simulate(scene(-0.4, 0.685, 0.0), true);
  EXPECT_EQ(r.dropped, 0);
  EXPECT_LT(r.deepest, 0.001);
  EXPECT_LT(r.moved, 0.0001) << r.moved;
}

TEST(PhantomContacts, AFastImpactIsNotAPhantom) {
  // The bag falls 1.5 m onto the table (5.4 m/s: up to 11 mm in one step, the first contact
  // that deep): deeper than 5 mm but no deeper than the boxes overlap; kept, and the bag ends
  // on the table instead of falling through it.
  const BagRun r = simulate(scene(-0.4, 0.685, 0.0, 0.18012910846009667 + 1.5), true, 1500);
  EXPECT_GT(r.deepest, kPhantomDepth);  // the impact went deeper than the bound in a step
  EXPECT_EQ(r.dropped, 0);
  EXPECT_NEAR(r.final_z, 0.15 + 0.030132524272867802, 0.003);  // on the table top
}

}  // namespace
}  // namespace robopack::sim::detail
