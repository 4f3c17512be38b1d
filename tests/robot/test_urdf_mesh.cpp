// The URDF reader on real vendor files (issue 27): meshes in every format, the package map,
// scale, an absent visual mesh, the reduction of a tree to the chain, world links.
#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/mesh.hpp"
#include "robopack/robot/model.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace robopack::robot {
namespace {

namespace fs = std::filesystem;
const fs::path kUr10 = fs::path(ROBOPACK_SOURCE_DIR) / "data/robots/ur10";

UrdfOptions ur10_options(const std::string& tip = "tool0") {
  UrdfOptions o;
  o.base_link = "base_link";
  o.tip_link = tip;
  o.packages["example-robot-data/robots/ur_description"] = kUr10;
  return o;
}

// A temporary folder removed at the end of the test.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) : path(fs::temp_directory_path() / ("robopack_" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return path / name;
  }
};

// The unit cube [0, 1]^3 in three formats.
const char* kAsciiStl = R"(solid cube
facet normal 0 0 -1
outer loop
vertex 0 0 0
vertex 1 1 0
vertex 1 0 0
endloop
endfacet
facet normal 0 0 -1
outer loop
vertex 0 0 0
vertex 0 1 0
vertex 1 1 0
endloop
endfacet
facet normal 0 0 1
outer loop
vertex 0 0 1
vertex 1 0 1
vertex 1 1 1
endloop
endfacet
endsolid cube
)";

const char* kObj = R"(v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 3 2
f 1 4 3
f 5 6 7 8
)";

const char* kDae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri">
      <mesh>
        <source id="pos">
          <float_array id="pos-array" count="9">0 0 0 100 0 0 0 100 0</float_array>
          <technique_common><accessor source="#pos-array" count="3" stride="3">
            <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
          </accessor></technique_common>
        </source>
        <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
        <triangles count="1"><input semantic="VERTEX" source="#verts" offset="0"/><p>0 1 2</p></triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene"><node id="n"><instance_geometry url="#tri"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";

Eigen::AlignedBox3d bounds(const Mesh& m) {
  Eigen::AlignedBox3d b;
  for (const auto& v : m.vertices) b.extend(v);
  return b;
}

TEST(MeshReader, BinaryStlOfTheUr10) {
  const auto m = load_mesh(kUr10 / "meshes/ur10/collision/base.stl", Vec3::Ones());
  EXPECT_EQ(m->vertices.size(), 808U);  // identical vertices joined (DEPENDENCIES.md)
  EXPECT_EQ(m->triangles.size(), (18384U - 84U) / 50U);  // a binary STL: 84-byte header, 50 bytes a triangle
  // The UR10 base: a cylinder of 75 mm radius.
  EXPECT_NEAR(bounds(*m).sizes().x(), 0.15, 0.001);
}

TEST(MeshReader, AsciiStlObjAndColladaWithScale) {
  const TempDir dir("mesh_formats");
  const auto stl = load_mesh(dir.write("cube.stl", kAsciiStl), Vec3(2, 3, 4));
  EXPECT_EQ(stl->triangles.size(), 3U);
  EXPECT_TRUE(bounds(*stl).max().isApprox(Vec3(2, 3, 4)));
  const auto obj = load_mesh(dir.write("cube.obj", kObj), Vec3::Constant(0.5));
  EXPECT_EQ(obj->triangles.size(), 4U);  // the quad triangulated
  EXPECT_TRUE(bounds(*obj).max().isApprox(Vec3(0.5, 0.5, 0.5)));
  // COLLADA in centimetres: 100 cm = 1 m; the up axis is ignored (URDF frames are as written).
  const auto dae = load_mesh(dir.write("tri.dae", kDae), Vec3::Ones());
  ASSERT_EQ(dae->triangles.size(), 1U);
  EXPECT_NEAR(bounds(*dae).max().x(), 1.0, 1e-9);
  EXPECT_NEAR(bounds(*dae).max().y(), 1.0, 1e-9);
  EXPECT_NEAR(bounds(*dae).max().z(), 0.0, 1e-9);
  EXPECT_THROW(load_mesh(dir.path / "absent.stl", Vec3::Ones()), Error);
  EXPECT_THROW(load_mesh(dir.write("junk.stl", "not a mesh"), Vec3::Ones()), Error);
}

TEST(MeshReader, PackageMapAndPaths) {
  PackageMap map{{"pkg", "/a"}, {"pkg/sub", "/b"}};
  EXPECT_EQ(resolve_mesh_path("package://pkg/m/x.stl", map, "/base"), fs::path("/a/m/x.stl"));
  EXPECT_EQ(resolve_mesh_path("package://pkg/sub/x.stl", map, "/base"), fs::path("/b/x.stl"));  // longest prefix
  EXPECT_EQ(resolve_mesh_path("file:///abs/x.stl", map, "/base"), fs::path("/abs/x.stl"));
  EXPECT_EQ(resolve_mesh_path("file://rel/x.stl", map, "/base"), fs::path("/base/rel/x.stl"));
  EXPECT_EQ(resolve_mesh_path("rel/x.stl", map, "/base"), fs::path("/base/rel/x.stl"));
  try {
    resolve_mesh_path("package://other/x.stl", map, "/base");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("package 'other'"), std::string::npos) << e.what();
  }
}

TEST(UrdfReader, TheVendorUr10LoadsUnchanged) {
  std::vector<std::string> warnings;
  UrdfOptions o = ur10_options();
  o.warnings = &warnings;
  const Model m = load_urdf(kUr10 / "urdf/ur10_robot.urdf", o);
  ASSERT_EQ(m.nq(), 6);
  EXPECT_EQ(m.links.front().name, "base_link");
  EXPECT_EQ(m.tip_name, "tool0");
  int meshes = 0;
  for (const Link& l : m.links)
    for (const Shape& s : l.shapes) meshes += s.kind == Shape::Kind::Mesh ? 1 : 0;
  EXPECT_EQ(meshes, 7);
  // The visual .dae files are not shipped: one warning per link, loading goes on.
  EXPECT_EQ(warnings.size(), 7U);
  EXPECT_NE(warnings.front().find("visual mesh"), std::string::npos);
  // Published geometry: at q = 0 the arm lies stretched along the base's -x... its tool at
  // 1.184 + 0.1157 + 0.0922 m (a2 + a3, d5, d6 of the UR10's DH table) from the shoulder.
  Data d = make_data(m);
  const Pose X = forward_kinematics(m, d, VecX::Zero(6));
  EXPECT_NEAR(std::hypot(X.translation().x(), X.translation().y()), std::hypot(0.612 + 0.5723, 0.1639 + 0.0922),
              1e-3);
  EXPECT_NEAR(X.translation().z(), 0.1273 - 0.1157, 1e-3);
  // Mass: the links' 32.8 kg.
  double mass = 0;
  for (const Link& l : m.links) mass += l.mass;
  EXPECT_NEAR(mass, 4.0 + 7.778 + 12.93 + 3.87 + 1.96 + 1.96 + 0.202, 1e-9);
}

TEST(UrdfReader, TreeReducedToTheChainAndTipCandidatesListed) {
  UrdfOptions o = ur10_options("");
  try {
    load_urdf(kUr10 / "urdf/ur10_robot.urdf", o);
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("name the tip link"), std::string::npos) << what;
    EXPECT_NE(what.find("tool0 (6 moving joints)"), std::string::npos) << what;
    EXPECT_NE(what.find("ee_link"), std::string::npos) << what;
  }
  // ee_link is another tip; its box is on the last link, the off-chain `base` frame is merged.
  const Model ee = load_urdf(kUr10 / "urdf/ur10_robot.urdf", ur10_options("ee_link"));
  EXPECT_EQ(ee.nq(), 6);
  EXPECT_EQ(ee.tip_name, "ee_link");
  // tool0's chain also carries ee_link's box (fixed off-chain child of wrist_3_link).
  const Model t0 = load_urdf(kUr10 / "urdf/ur10_robot.urdf", ur10_options());
  EXPECT_EQ(t0.links.back().shapes.size(), 2U);
  // The `world` root (no geometry, fixed to base_link at the identity) is skipped without a base link.
  UrdfOptions w = ur10_options();
  w.base_link.clear();
  EXPECT_EQ(load_urdf(kUr10 / "urdf/ur10_robot.urdf", w).links.front().name, "base_link");
  // A tip not below the base.
  UrdfOptions bad = ur10_options("base_link");
  bad.base_link = "wrist_1_link";
  EXPECT_THROW(load_urdf(kUr10 / "urdf/ur10_robot.urdf", bad), Error);
}

TEST(UrdfReader, CollisionMeshErrorsNameTheLink) {
  // Without the package map the collision meshes cannot be found.
  UrdfOptions o = ur10_options();
  o.packages.clear();
  try {
    load_urdf(kUr10 / "urdf/ur10_robot.urdf", o);
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("link 'base_link'"), std::string::npos) << what;
    EXPECT_NE(what.find("robot.packages"), std::string::npos) << what;
  }
  // A relative mesh path, scaled, against the URDF's folder.
  const TempDir dir("urdf_scale");
  dir.write("cube.obj", kObj);
  const auto urdf = dir.write("r.urdf", R"(<robot name="r">
  <link name="a"><collision><geometry><mesh filename="cube.obj" scale="0.1 0.2 0.3"/></geometry></collision>
  <visual><geometry><mesh filename="package://nowhere/v.dae"/></geometry></visual></link>
  <link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)");
  std::vector<std::string> warnings;
  UrdfOptions plain;
  plain.warnings = &warnings;
  const Model m = load_urdf(urdf, plain);
  ASSERT_EQ(m.links.front().shapes.size(), 1U);
  const Shape& s = m.links.front().shapes.front();
  ASSERT_EQ(s.kind, Shape::Kind::Mesh);
  EXPECT_TRUE(bounds(*s.mesh).max().isApprox(Vec3(0.1, 0.2, 0.3)));
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_NE(warnings.front().find("package 'nowhere'"), std::string::npos) << warnings.front();
}

}  // namespace
}  // namespace robopack::robot
