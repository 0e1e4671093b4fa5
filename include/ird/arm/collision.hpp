// What the arm's links must keep clear of, and how far they are from it: the scene's objects,
// the robot's own base, and the arm's other (non-adjacent) links. One list of checks serves the
// planner (with gradients), the scene reader (start and goal) and the tests' dense sweeps.
// Allocation-free.
#pragma once

#include <string>
#include <vector>

#include "ird/arm/kinematics.hpp"
#include "ird/arm/scene.hpp"

namespace ird::arm {

/// One pair the planner keeps apart: link capsule `capsule` (index into
/// JacoKinematics::capsules()) and either an object of the scene, the robot's base, or another
/// link capsule `other`.
struct CollisionCheck {
  enum class Kind { kObject, kBase, kSelf };
  Kind kind;
  int capsule;
  int other;  ///< the Object for kObject, the other capsule for kSelf, unused for kBase
};

/// The robot's base as its links see it: a vertical capsule of the shoulder capsule's radius
/// around the base's z axis from the mount (5 cm below the base plane, the lowest table top of
/// random scenes) up to joint 1. It holds the solid cylinder of that radius between those
/// heights; what it adds lies in the shoulder's capsule or under the table top. Objects keep
/// out of a larger cylinder (scene_io.hpp).
inline constexpr double kBaseBodyRadius = 0.06;  ///< m
inline const Vec3 kBaseAxisBottom{0.0, 0.0, -0.05};
inline const Vec3 kBaseAxisTop{0.0, 0.0, 0.15675};  ///< joint 1's height

/// Every check, objects first (capsule-major, as before), then the base, then self pairs.
/// Base: the capsules of link 4 onwards (link 1 stands on the base, link 2 turns about joint 2
/// just above it, link 3 cannot reach it) against the base body. Self: capsule pairs that are
/// not neighbours in the chain (docs/arm.md, "Collision"); link 7's capsule lies inside the
/// hand's, so only the hand is checked.
const std::vector<CollisionCheck>& collision_checks();
/// Number of object checks at the head of collision_checks().
inline constexpr int kNumObjectChecks = kNumCapsules * kNumObjects;

/// "link 4 and the vase", "the hand and the robot's base", "link 2 and the hand".
std::string check_label(const CollisionCheck& c);

/// Signed surface-to-surface distance between a segment a–b of radius r and the base body (negative on overlap), with
/// witnesses as clearance() in scene.hpp.
double base_clearance(const Vec3& a, const Vec3& b, double r, Vec3* on_link, Vec3* on_object);

/// A lower bound of check_clearance, from the capsule's midpoint (cheap: no closest points
/// between segments, no search along the table's).
double check_lower_bound(const JacoKinematics& kin, const KinematicsData& data, const Scene& scene,
                         const CollisionCheck& check);

/// Clearance of one check at the configuration whose kinematics are in `data` (m, negative on
/// overlap). With `gradient`, also d clearance / d q (7); `jacobian` is scratch space.
double check_clearance(const JacoKinematics& kin, const KinematicsData& data, const Scene& scene,
                       const CollisionCheck& check, Config* gradient, PointJacobian& jacobian);

/// A planner row: the smallest clearance of one check at the K + 1 sub-steps s = j/K of the
/// segment q0 → q1 (joint-space interpolation (1 − s) q0 + s q1, both ends included, the first
/// of equal values winning). With g0, g1: its gradient with respect to q0 and q1, (1 − s*) and s*
/// times the check's gradient at the minimising sub-step (exact where that minimiser is unique).
double segment_clearance(const JacoKinematics& kin, const Scene& scene, const CollisionCheck& check, const Config& q0,
                         const Config& q1, int substeps, Config* g0, Config* g1);

/// Smallest clearance over every check at configuration q, and which check (index into
/// collision_checks()) when not null.
double all_checks_clearance(const JacoKinematics& kin, const Scene& scene, const Config& q, int* which = nullptr);

/// The smallest clearance of a trajectory executed by linear interpolation in joint space,
/// sampled at `substeps` equal sub-steps of every segment (both waypoints included), over every
/// check: the dense check of the planner's result and of the tests.
struct SweepMinimum {
  double clearance = 0;  ///< m
  int segment = 0;       ///< between waypoints segment and segment + 1
  double s = 0;          ///< where in the segment, 0..1
  int check = 0;         ///< index into collision_checks()
};
SweepMinimum min_swept_clearance(const JacoKinematics& kin, const Scene& scene, const std::vector<Config>& waypoints,
                                 int substeps);

}  // namespace ird::arm
