// The arm as a domain: environments are scenes, planning is the TrajOpt-style optimiser, and
// trajectories are compared by the mean distance between their end-effector paths.
#pragma once

#include <memory>

#include "ird/arm/planner.hpp"
#include "ird/core/domain.hpp"

namespace ird::arm {

struct ArmSpec {
  static constexpr const char* kSettingsName = "ArmSpec";
  double weight_min = -1.0;  ///< proxy space: every weight in [weight_min, weight_max]
  double weight_max = 1.0;
  double feasible_epsilon = 0.05;  ///< m: mean end-effector distance that counts as the same behaviour
  PlannerOptions planner;

  /// The field list (ird/core/settings.hpp): a world's "domain" object besides "kind".
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("weight_min", weight_min)
                 .doc("proxy space: every weight in [weight_min, weight_max]")
                 .why("the paper's slider range"));
    a->Visit(field("weight_max", weight_max).doc("the proxy space's upper end").why("as weight_min"));
    a->Visit(field("feasible_epsilon", feasible_epsilon)
                 .at_least(0)
                 .doc("m: mean end-effector distance that counts as the same behaviour (feasible sets)")
                 .why("5 cm of mean end-effector distance (not tuned)"));
    a->Visit(nested("planner", planner, "the trajectory optimiser"));
  }
  void validate(const std::string& where) const;
};

/// A planned arm trajectory: waypoints, and for visualisation every frame's pose per waypoint.
class ArmTrajectory final : public Trajectory {
 public:
  ArmTrajectory(std::vector<Config> waypoints, const JacoKinematics& kin, PlannerSummary summary);
  const std::string& key() const override { return key_; }
  /// {"waypoints": [[7 angles]...], "end_effector": [[x,y,z]...],
  ///  "frames": [[{"position": [..], "quaternion": [w,x,y,z]} × 9] per waypoint], "planner": {...}}
  json to_json() const override;
  const std::vector<Config>& waypoints() const { return waypoints_; }
  const std::vector<Vec3>& end_effector() const { return ee_; }
  const PlannerSummary& summary() const { return summary_; }

 private:
  std::vector<Config> waypoints_;
  std::vector<Vec3> ee_;
  std::vector<std::array<Eigen::Isometry3d, kNumFrames>> frames_;
  PlannerSummary summary_;
  std::string key_;
};

class ArmEnvironment final : public Environment {
 public:
  ArmEnvironment(std::shared_ptr<const JacoKinematics> kin, std::shared_ptr<const ArmSpec> spec, Scene scene);
  const std::string& name() const override { return scene_.name; }
  /// The optimiser's result with PlannerSummary's status mapped: converged → kLocallyOptimal,
  /// iteration_limit → kNotConverged, infeasible (a clearance violated by more than
  /// constraint_tolerance) → kInfeasible. The planner keeps its own memory (workspace unused).
  Plan plan(const Vector& theta, PlannerWorkspace* workspace = nullptr) const override;
  /// refine_trajectory from `start` (an ArmTrajectory of as many waypoints as the planner's),
  /// its status mapped as plan()'s.
  Plan plan_from(const Vector& theta, const Trajectory& start, PlannerWorkspace* workspace = nullptr) const override;
  Vector features(const Trajectory& t) const override;
  /// −c_s·Σ_t |q_{t+1} − q_t|²: the smoothness cost the planner trades against θ·φ.
  double fixed_reward(const Trajectory& t) const override;
  double distance(const Trajectory& a, const Trajectory& b) const override;
  std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string& where) const override;
  json to_json() const override;
  /// True for the default SCO planner with its own QP solver (pure Eigen, thread-safe); false
  /// when Ipopt is involved (MUMPS is not thread-safe: every Ipopt call holds one process-wide
  /// lock, so threads would only wait for each other).
  bool concurrent_planning() const override;
  const Scene& scene() const { return scene_; }

 private:
  std::shared_ptr<const JacoKinematics> kin_;
  std::shared_ptr<const ArmSpec> spec_;
  Scene scene_;
};

class ArmDomain final : public Domain {
 public:
  explicit ArmDomain(ArmSpec spec = {}, const std::string& where = "arm spec");
  std::string kind() const override { return "arm"; }
  const std::vector<std::string>& feature_names() const override { return names_; }
  const Box& proxy_space() const override { return box_; }
  double feasible_epsilon() const override { return spec_->feasible_epsilon; }
  std::unique_ptr<Environment> random_environment(Rng& rng, const std::string& name) const override;
  std::unique_ptr<Environment> parse_environment(const json& j, const std::string& where) const override;
  json to_json() const override;
  json problem_json() const override;
  /// Reads {"kind": "arm", "weight_min", "weight_max", "feasible_epsilon", "planner": {...}}.
  static ArmSpec parse_spec(const json& j, const std::string& where);
  const JacoKinematics& kinematics() const { return *kin_; }

 private:
  std::shared_ptr<const JacoKinematics> kin_;
  std::shared_ptr<const ArmSpec> spec_;
  std::vector<std::string> names_;
  Box box_;
};

}  // namespace ird::arm
