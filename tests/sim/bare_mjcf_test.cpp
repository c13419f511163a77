// A bare MJCF model completed as a URDF is: a floor where the world has none, a free joint on a
// root body welded to the world; one held by joints is refused, naming them.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "../test_util.hpp"
#include "evogait/sim/robot.hpp"
#include "menagerie_quadruped.hpp"
#include "numbered_urdf.hpp"

namespace evogait {
namespace {

namespace fs = std::filesystem;
using test::ReplaceAll;

using Scratch = test::ScratchDir;

// A robot file of the Menagerie kind (go1.xml without its scene.xml) has no floor: it gets one,
// and stands on it as the model with a floor does.
TEST(BareMjcf, AModelWithoutAFloorGetsOne) {
  Scratch s;
  const std::string with_floor = test::MenagerieQuadruped();
  const std::string floor = "<geom name=\"floor\" type=\"plane\" size=\"5 5 0.1\"/>";
  ASSERT_NE(with_floor.find(floor), std::string::npos);
  std::vector<std::string> notes;
  const auto robot = Robot::FromModel(s.Write("go.xml", ReplaceAll(with_floor, floor, "")), &notes);
  EXPECT_EQ(notes[0], "added a floor plane (the model has none)");
  EXPECT_NE(robot->model_text().find("<geom name=\"floor\" type=\"plane\" size=\"10 10 0.1\"/>"),
            std::string::npos);
  const auto reference = Robot::FromModel(s.Write("ref.xml", with_floor));
  EXPECT_DOUBLE_EQ(robot->standing_height(), reference->standing_height());
  EXPECT_EQ(robot->feet().size(), 4u);
  // A model with a floor is read as it is.
  EXPECT_EQ(reference->model_text(), with_floor);
}

// A root body without joints is welded to the world; it gets the free joint a walking robot
// needs. One held by other joints cannot be made free-floating: refused, naming them.
TEST(BareMjcf, AWeldedRootGetsAFreeJointAHeldOneIsRefused) {
  Scratch s;
  const std::string free = test::MenagerieQuadruped();
  ASSERT_NE(free.find("<freejoint/>"), std::string::npos);
  std::vector<std::string> notes;
  // Its keyframe has no free joint's coordinates either.
  const std::string welded =
      ReplaceAll(ReplaceAll(free, "<freejoint/>", ""), "qpos=\"0 0 0.27 1 0 0 0 ", "qpos=\"");
  const auto robot = Robot::FromModel(s.Write("welded.xml", welded), &notes);
  EXPECT_EQ(notes[0], "added a free joint to body 'trunk' (it was welded to the world)");
  EXPECT_EQ(robot->model()->jnt_type[0], mjJNT_FREE);
  EXPECT_EQ(robot->torso_body(), mj_name2id(robot->model(), mjOBJ_BODY, "trunk"));
  EXPECT_EQ(robot->standing_source(), "keyframe 'home'");
  EXPECT_DOUBLE_EQ(robot->standing_height(),
                   Robot::FromModel(s.Write("free.xml", free))->standing_height());

  std::string held = free.substr(0, free.find("<keyframe>")) + "</mujoco>\n";
  held = ReplaceAll(held, "<freejoint/>",
                    "<joint name=\"rootx\" type=\"slide\" axis=\"1 0 0\"/><joint name=\"rootz\" "
                    "type=\"slide\" axis=\"0 0 1\"/>");
  const fs::path planar = s.Write("planar.xml", held);
  EXPECT_EQ(test::ErrorOf([&] { Robot::FromModel(planar); }),
            planar.string() +
                ": body 'trunk' is held to the world by joints 'rootx', 'rootz', not a free "
                "joint: evogait walks free-floating robots, and one held by joints (a planar "
                "model, a mechanism) cannot be made one");
}

// The completed text finds the model's meshes where the file did.
TEST(BareMjcf, ACompletedModelFindsItsMeshes) {
  Scratch s;
  fs::create_directories(s.dir / "assets");
  test::WriteStlCube(s.dir / "assets" / "box.stl", 0.05f);
  std::string xml =
      ReplaceAll(test::MenagerieQuadruped(), "<worldbody>",
                 "<asset><mesh name=\"box\" file=\"assets/box.stl\"/></asset><worldbody>");
  xml = ReplaceAll(xml, "<geom class=\"visual\" type=\"box\" size=\"0.19 0.05 0.05\"/>",
                   "<geom class=\"visual\" type=\"mesh\" mesh=\"box\"/>");
  xml = ReplaceAll(xml, "<geom name=\"floor\" type=\"plane\" size=\"5 5 0.1\"/>", "");
  const auto robot = Robot::FromModel(s.Write("meshy.xml", xml));
  EXPECT_EQ(robot->model()->nmesh, 1);
}

// The text a run records loads from any folder: its includes and asset folders are made absolute
// (MuJoCo resolves them against the model's own folder); a model naming no file keeps its text.
TEST(BareMjcf, ARecordedModelFindsItsIncludesAndMeshesFromAnyFolder) {
  Scratch s;
  fs::create_directories(s.dir / "robot" / "assets");
  test::WriteStlCube(s.dir / "robot" / "assets" / "box.stl", 0.05f);
  s.Write("robot/assets.xml",
          "<mujocoinclude><asset><mesh name=\"box\" file=\"box.stl\"/></asset></mujocoinclude>");
  std::string xml = ReplaceAll(test::MenagerieQuadruped(), "<worldbody>",
                               "<include file=\"assets.xml\"/><worldbody>");
  xml = ReplaceAll(xml, "autolimits=\"true\"/>", "autolimits=\"true\" meshdir=\"assets\"/>");
  xml = ReplaceAll(xml, "<geom class=\"visual\" type=\"box\" size=\"0.19 0.05 0.05\"/>",
                   "<geom class=\"visual\" type=\"mesh\" mesh=\"box\"/>");
  s.Write("robot/meshy.xml", xml);
  std::shared_ptr<const Robot> robot;
  {
    test::InFolder in(s.dir);
    robot = Robot::FromModel("robot/meshy.xml");
  }
  const std::string dir = fs::weakly_canonical(s.dir).string();
  EXPECT_NE(robot->model_text().find("<include file=\"" + dir + "/robot/assets.xml\"/>"),
            std::string::npos)
      << robot->model_text();
  EXPECT_NE(robot->model_text().find("meshdir=\"" + dir + "/robot/assets/\""), std::string::npos);
  test::InFolder elsewhere(s.dir / "elsewhere");
  EXPECT_EQ(Robot::FromModelString(robot->model_text(), "meshy")->model()->nmesh, 1);

  const fs::path plain = s.Write("plain.xml", test::MenagerieQuadruped());
  EXPECT_EQ(Robot::FromModel(plain)->model_text(), test::MenagerieQuadruped());
}

}  // namespace
}  // namespace evogait
