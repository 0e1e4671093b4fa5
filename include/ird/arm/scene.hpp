// The household scene of the paper's arm study, in the robot's base frame (metres): a table
// (axis-aligned box), a vase (vertical capsule), a person (head sphere, torso capsule), and the
// task: start and goal configurations (the goal may be given as an end-effector position and
// solved by inverse kinematics when the scene is read).
#pragma once

#include <string>

#include "ird/arm/kinematics.hpp"
#include "ird/core/common.hpp"

namespace ird::arm {

struct Sphere {
  Vec3 center;
  double radius;
};
struct Capsule {
  Vec3 a, b;
  double radius;
};
struct AlignedBox {
  Vec3 center;
  Vec3 half_extent;
  double top() const { return center.z() + half_extent.z(); }
};

/// Objects a link must keep clear of, in this order.
enum Object { kTable = 0, kVase = 1, kHead = 2, kTorso = 3, kNumObjects = 4 };

struct Scene {
  std::string name;
  AlignedBox table;
  Capsule vase;
  Sphere head;
  Capsule torso;
  Config start;
  Config goal;
};

/// Distance between a point and the nearest point of each shape (0 inside; ≥ 0).
double distance(const Vec3& p, const AlignedBox& b, Vec3* nearest = nullptr);
double distance(const Vec3& p, const Capsule& c, Vec3* nearest = nullptr);  ///< to the surface, ≥ 0
double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b, Vec3* nearest = nullptr);
/// Closest points c1 on segment p1–q1 and c2 on p2–q2 (degenerate and parallel segments handled).
void closest_points_segments(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3& c1, Vec3& c2);

/// Signed clearance between a link capsule (world segment a–b, radius r) and an object:
/// surface-to-surface distance, negative when they overlap. `on_link` and `on_object` get the
/// witness points (on the segment and on the object's core) whose difference gives the
/// gradient direction.
double clearance(const Vec3& a, const Vec3& b, double r, const Scene& s, Object o, Vec3* on_link, Vec3* on_object);

}  // namespace ird::arm
