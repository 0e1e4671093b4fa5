// The scene reader's errors for every kind of bad input (each naming its JSON path), the round
// trip, and the bundled training scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "ird/arm/scene.hpp"
#include "ird/arm/scene_io.hpp"
#include "ird/io/json_reader.hpp"

namespace ird::arm {
namespace {

constexpr double kPi = std::numbers::pi;

// ---- Reading scenes --------------------------------------------------------------------------

// A valid scene: the robot on the table (top at z = 0), vase in front, person beyond the
// table's far edge; the start with the arm upright, the goal by inverse kinematics.
constexpr const char* kScene = R"({
  "name": "test-scene",
  "table": {"center": [0.3, 0.0, -0.375], "half_extent": [0.55, 0.8, 0.375]},
  "vase": {"base": [0.45, 0.25, 0.0], "height": 0.25, "radius": 0.05},
  "person": {"head": {"center": [1.1, -0.3, 0.87], "radius": 0.1},
             "torso": {"base": [1.1, -0.3, 0.15], "top": [1.1, -0.3, 0.65], "radius": 0.15}},
  "start": [0, 3.141592653589793, 0, 3.141592653589793, 0, 3.141592653589793, 0],
  "goal": {"end_effector": [0.45, -0.2, 0.2]}
})";
const std::string kWhere = "scenes.json: environments[0]";

json valid_scene() { return json::parse(kScene); }

Config upright() {
  Config q = Config::Zero();
  q[1] = q[3] = q[5] = kPi;
  return q;
}

json config_json(const Config& q) {
  json a = json::array();
  for (int j = 0; j < kDof; ++j) a.push_back(q[j]);
  return a;
}

// Expects parse_scene to throw an InputError whose message starts "<where>.<field>: " and
// contains `what`.
void expect_error(const json& j, const std::string& field, const std::string& what = "") {
  const JacoKinematics kin;
  try {
    parse_scene(j, kWhere, kin);
    ADD_FAILURE() << "no error for " << field;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(kWhere + "." + field + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(SceneParse, ValidSceneAndEndEffectorGoal) {
  const JacoKinematics kin;
  const Scene s = parse_scene(valid_scene(), kWhere, kin);
  EXPECT_EQ(s.name, "test-scene");
  EXPECT_EQ(s.start, upright());
  // The vase's capsule spans exactly base.z .. base.z + height.
  EXPECT_NEAR(s.vase.a.z() - s.vase.radius, 0.0, 1e-15);
  EXPECT_NEAR(s.vase.b.z() + s.vase.radius, 0.25, 1e-15);
  // The goal by inverse kinematics: within 1 mm, within limits, collision-free.
  KinematicsData data;
  kin.forward(s.goal, data);
  EXPECT_LT((data.frame[kEndEffector].translation() - Vec3(0.45, -0.2, 0.2)).norm(), 1e-3);
  EXPECT_TRUE((s.goal.array() >= kin.limits().lower.array()).all());
  EXPECT_TRUE((s.goal.array() <= kin.limits().upper.array()).all());
  EXPECT_GE(configuration_clearance(kin, s, s.goal), 0.0);
}

TEST(SceneParse, NonFiniteNumbers) {
  json j = valid_scene();
  j["table"]["center"][1] = std::numeric_limits<double>::quiet_NaN();
  expect_error(j, "table.center[1]", "finite");
  j = valid_scene();
  j["person"]["head"]["radius"] = std::numeric_limits<double>::infinity();
  expect_error(j, "person.head.radius", "finite");
  j = valid_scene();
  j["start"][2] = -std::numeric_limits<double>::infinity();
  expect_error(j, "start[2]", "finite");
  j = valid_scene();
  j["goal"]["end_effector"][0] = std::numeric_limits<double>::quiet_NaN();
  expect_error(j, "goal.end_effector[0]", "finite");
  j = valid_scene();
  j["vase"]["height"] = "tall";
  expect_error(j, "vase.height", "number");
}

TEST(SceneParse, NonPositiveSizes) {
  json j = valid_scene();
  j["table"]["half_extent"][2] = 0.0;
  expect_error(j, "table.half_extent[2]", "positive");
  j = valid_scene();
  j["vase"]["radius"] = -0.05;
  expect_error(j, "vase.radius", "positive");
  j = valid_scene();
  j["vase"]["height"] = -0.2;
  expect_error(j, "vase.height", "positive");
  j = valid_scene();
  j["vase"]["height"] = 0.08;  // lower than its diameter
  expect_error(j, "vase.height", "twice the radius");
  j = valid_scene();
  j["person"]["head"]["radius"] = 0.0;
  expect_error(j, "person.head.radius", "positive");
  j = valid_scene();
  j["person"]["torso"]["radius"] = -0.1;
  expect_error(j, "person.torso.radius", "positive");
}

TEST(SceneParse, ShapeErrors) {
  // Wrong array lengths.
  json j = valid_scene();
  j["start"].erase(6);
  expect_error(j, "start", "expected 7 numbers");
  j = valid_scene();
  j["table"]["center"] = {0.3, 0.0};
  expect_error(j, "table.center", "expected 3 numbers");
  j = valid_scene();
  j["goal"] = {0, 1, 2};
  expect_error(j, "goal", "expected 7 numbers");
  j = valid_scene();
  j["goal"]["end_effector"] = {0.4, 0.1, 0.2, 1.0};
  expect_error(j, "goal.end_effector", "expected 3 numbers");
  // A goal that is neither joint angles nor an end-effector position.
  j = valid_scene();
  j["goal"] = "over there";
  expect_error(j, "goal", "joint angles or");
  // Unknown fields at every level.
  j = valid_scene();
  j["colour"] = "blue";
  expect_error(j, "colour", "unknown field");
  j = valid_scene();
  j["vase"]["colour"] = "blue";
  expect_error(j, "vase.colour", "unknown field");
  j = valid_scene();
  j["person"]["legs"] = 2;
  expect_error(j, "person.legs", "unknown field");
  j = valid_scene();
  j["person"]["torso"]["bottom"] = {0, 0, 0};
  expect_error(j, "person.torso.bottom", "unknown field");
  j = valid_scene();
  j["goal"]["orientation"] = {0, 0, 0, 1};
  expect_error(j, "goal.orientation", "unknown field");
  // Missing fields.
  j = valid_scene();
  j["person"].erase("torso");
  expect_error(j, "person.torso", "missing");
  j = valid_scene();
  j.erase("name");
  expect_error(j, "name", "missing");
}

TEST(SceneParse, ObjectsInsideTheBase) {
  // The table under the robot with its top above the base plane.
  json j = valid_scene();
  j["table"]["center"][2] = -0.355;  // top at z = 0.02
  expect_error(j, "table", "robot's base");
  // A vase on the base.
  j = valid_scene();
  j["vase"]["base"] = {0.1, 0.0, 0.0};
  expect_error(j, "vase", "robot's base");
  // A head dipping into the top of the base cylinder.
  j = valid_scene();
  j["person"]["head"] = {{"center", {0.1, 0.1, 0.35}}, {"radius", 0.1}};
  expect_error(j, "person.head", "robot's base");
  // A torso beside the arm, reaching into the cylinder's side.
  j = valid_scene();
  j["person"]["torso"] = {{"base", {0.2, 0.0, 0.1}}, {"top", {0.2, 0.0, 0.6}}, {"radius", 0.1}};
  expect_error(j, "person.torso", "robot's base");
  // Near is fine: the table flush with the base plane (valid_scene), a head 1 mm beside the
  // cylinder.
  const JacoKinematics kin;
  j = valid_scene();
  j["person"]["head"] = {{"center", {0.0, 0.25, 0.2}}, {"radius", 0.099}};
  EXPECT_NO_THROW(parse_scene(j, kWhere, kin));
}

TEST(SceneParse, ConfigurationsOutsideLimitsOrInCollision) {
  const JacoKinematics kin;
  json j = valid_scene();
  j["start"][1] = 0.5;  // joint 2's lower limit is 47°
  expect_error(j, "start[1]", "outside its limits");
  j = valid_scene();
  j["start"][0] = 7.0;  // beyond the ±2π bound of a continuous joint
  expect_error(j, "start[0]", "outside its limits");
  j = valid_scene();
  Config bad = upright();
  bad[3] = 0.1;  // joint 4's lower limit is 30°
  j["goal"] = config_json(bad);
  expect_error(j, "goal[3]", "outside its limits");

  // The upright arm runs through a head hanging above the robot.
  j = valid_scene();
  j["person"]["head"] = {{"center", {0.0, 0.0, 0.9}}, {"radius", 0.1}};
  expect_error(j, "start", "collides with the person's head");

  // A goal with the hand inside the table (found by IK with the collision check off).
  const Scene s = parse_scene(valid_scene(), kWhere, kin);
  const auto in_table =
      solve_position_ik(kin, s, Vec3(0.5, -0.2, -0.05), upright(), 1e-3, -std::numeric_limits<double>::infinity());
  ASSERT_TRUE(in_table.has_value());
  ASSERT_LT(configuration_clearance(kin, s, *in_table), 0.0);
  j = valid_scene();
  j["goal"] = config_json(*in_table);
  expect_error(j, "goal", "collides with the table");
  j["start"] = config_json(*in_table);
  expect_error(j, "start", "collides with the table");

  // An end-effector goal out of reach, or inside the table.
  j = valid_scene();
  j["goal"]["end_effector"] = {3.0, 0.0, 0.2};
  expect_error(j, "goal.end_effector", "inverse kinematics");
  j["goal"]["end_effector"] = {0.5, -0.2, -0.05};
  expect_error(j, "goal.end_effector", "inverse kinematics");
}

TEST(SceneParse, RoundTrip) {
  const JacoKinematics kin;
  const Scene a = parse_scene(valid_scene(), kWhere, kin);
  const json written = scene_json(a);
  const Scene b = parse_scene(written, "round trip", kin);
  EXPECT_EQ(b.name, a.name);
  EXPECT_TRUE(b.table.center.isApprox(a.table.center, 1e-14));
  EXPECT_TRUE(b.table.half_extent.isApprox(a.table.half_extent, 1e-14));
  EXPECT_LT((b.vase.a - a.vase.a).norm() + (b.vase.b - a.vase.b).norm(), 1e-14);
  EXPECT_EQ(b.vase.radius, a.vase.radius);
  EXPECT_EQ(b.head.center, a.head.center);
  EXPECT_EQ(b.head.radius, a.head.radius);
  EXPECT_EQ(b.torso.a, a.torso.a);
  EXPECT_EQ(b.torso.b, a.torso.b);
  EXPECT_EQ(b.torso.radius, a.torso.radius);
  EXPECT_EQ(b.start, a.start);
  EXPECT_EQ(b.goal, a.goal);  // written as joint angles: no second inverse kinematics
  // Writing again gives the same document (up to the vase's last bits).
  const json again = scene_json(b);
  EXPECT_EQ(again["start"], written["start"]);
  EXPECT_EQ(again["goal"], written["goal"]);
  EXPECT_EQ(again["person"], written["person"]);
  EXPECT_NEAR(again["vase"]["height"].get<double>(), 0.25, 1e-14);
}

TEST(SceneParse, BundledTrainingScenes) {
  // examples/arm/train3.json: every scene valid, start and goal clear of the planner's margin.
  const JacoKinematics kin;
  const std::string path = std::string(IRD_DATA_DIR) + "/examples/arm/train3.json";
  const json world = read_json_file(path);
  ASSERT_EQ(world.at("environments").size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const Scene s = parse_scene(world["environments"][i], path + ": environments[" + std::to_string(i) + "]", kin);
    EXPECT_GE(configuration_clearance(kin, s, s.start), 0.03) << s.name;
    EXPECT_GE(configuration_clearance(kin, s, s.goal), 0.03) << s.name;
  }
}

}  // namespace
}  // namespace ird::arm
