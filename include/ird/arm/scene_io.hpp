// Arm scenes as JSON (format: docs/arm.md, "Scenes"; schema: docs/schemas/arm_scene.schema.json),
// the validity rules every scene obeys, position inverse kinematics for goals given as an
// end-effector position, and a seeded generator of random scenes for test sets.
#pragma once

#include <optional>
#include <string>

#include "ird/arm/scene.hpp"
#include "ird/core/common.hpp"

namespace ird::arm {

/// The robot's base as a keep-out cylinder around the base frame's z axis, from z = 0 (the
/// plane the robot stands on) up to kBaseHeight: no object may reach into it. Touching its
/// surface is allowed, so a table whose top is at z <= 0 may extend under the robot.
inline constexpr double kBaseRadius = 0.15;  ///< m
inline constexpr double kBaseHeight = 0.30;  ///< m

/// Smallest signed clearance (m) between any of the arm's link capsules at joint angles q and
/// any object of the scene (negative: a collision). `link` gets the capsule's index into
/// JacoKinematics::capsules() and `object` the object, when not null. Allocation-free.
double configuration_clearance(const JacoKinematics& kin, const Scene& scene, const Config& q, int* link = nullptr,
                               Object* object = nullptr);

/// Position inverse kinematics: joint angles within the joint limits placing the end effector
/// within `tolerance` (m) of `target` (m, base frame) with a clearance of at least
/// `min_clearance` (m) in every collision check (collision.hpp: objects, base, self). Damped
/// least squares on the position Jacobian from `reference` and from 24 fixed pseudo-random seeds; of the solutions
/// found, the nearest to `reference` in joint space. Deterministic; nullopt when no seed succeeds.
std::optional<Config> solve_position_ik(const JacoKinematics& kin, const Scene& scene, const Vec3& target,
                                        const Config& reference, double tolerance = 1e-3, double min_clearance = 0.0);

/// Reads one scene. `where` (file and JSON path, e.g. "train.json: environments[1]") prefixes
/// every error. A goal given as {"end_effector": [x, y, z]} is solved by solve_position_ik from
/// the start (tolerance 1 mm, collision-free). Throws InputError naming the field on: unknown
/// or missing fields, arrays of the wrong length, non-finite numbers, radii, extents or heights
/// <= 0, a vase lower than twice its radius, an object reaching into the robot's base
/// (kBaseRadius, kBaseHeight), a start or goal outside kin.limits() or in collision
/// (any collision check of collision.hpp below 0: objects, the robot's base, the arm's own
/// links), an end-effector goal that inverse kinematics cannot reach.
Scene parse_scene(const json& j, const std::string& where, const JacoKinematics& kin);

/// The scene as JSON in the format parse_scene reads; the goal is written as joint angles.
/// The vase must be vertical (vase.b directly above vase.a), as parse_scene makes it.
json scene_json(const Scene& scene);

/// A random valid scene (the layout is described in docs/arm.md, "Random scenes"): a table
/// under and in front of the robot, a vase on it, a person standing 0.6–1.0 m from the base
/// beside the table, and a task of carrying something 0.4–0.7 m across the table past the
/// vase; start and goal are collision-free with a 5 cm clearance. Deterministic for the same
/// generator state; throws InputError if no valid scene is found within a bounded number of
/// attempts (not expected).
Scene random_scene(Rng& rng, const std::string& name, const JacoKinematics& kin);

}  // namespace ird::arm
