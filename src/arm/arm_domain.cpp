#include "ird/arm/arm_domain.hpp"

#include <cmath>
#include <cstring>

#include "ird/arm/scene_io.hpp"
#include "ird/config.hpp"
#include "ird/io/json_reader.hpp"
#include "ird/io/settings_json.hpp"

namespace ird::arm {

void ArmSpec::validate(const std::string& where) const {
  if (!std::isfinite(weight_min) || !std::isfinite(weight_max) || !(weight_min < weight_max))
    throw InputError(where + ": weight_min < weight_max expected");
  std::string error;
  if (!check_fields(*this, &error)) throw InputError(where + ": " + error);
}

// ---------------------------------------------------------------------------------------------
ArmTrajectory::ArmTrajectory(std::vector<Config> waypoints, const JacoKinematics& kin, PlannerSummary summary)
    : waypoints_(std::move(waypoints)), summary_(std::move(summary)) {
  KinematicsData data;
  for (const Config& q : waypoints_) {
    kin.forward(q, data);
    ee_.push_back(data.frame[kEndEffector].translation());
    frames_.push_back(data.frame);
  }
  // Key: the angles' bytes; trajectories from the deterministic planner repeat exactly.
  key_.resize(waypoints_.size() * sizeof(Config));
  for (std::size_t t = 0; t < waypoints_.size(); ++t)
    std::memcpy(&key_[t * sizeof(Config)], waypoints_[t].data(), sizeof(Config));
}

json ArmTrajectory::to_json() const {
  json w = json::array(), ee = json::array(), frames = json::array();
  for (std::size_t t = 0; t < waypoints_.size(); ++t) {
    w.push_back(to_json_array(waypoints_[t]));
    ee.push_back(to_json_array(ee_[t]));
    json poses = json::array();
    for (const auto& f : frames_[t]) {
      Eigen::Quaterniond q(f.rotation());
      poses.push_back({{"position", to_json_array(f.translation())}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}});
    }
    frames.push_back(poses);
  }
  return {{"waypoints", w},
          {"end_effector", ee},
          {"frames", frames},
          {"planner",
           {{"status", PlannerSummary::status_name(summary_.status)},
            {"iterations", summary_.iterations},
            {"objective", summary_.objective},
            {"max_violation", summary_.max_violation}}}};  // no wall time: tables must be reproducible
}

// ---------------------------------------------------------------------------------------------
ArmEnvironment::ArmEnvironment(std::shared_ptr<const JacoKinematics> kin, std::shared_ptr<const ArmSpec> spec,
                               Scene scene)
    : kin_(std::move(kin)), spec_(std::move(spec)), scene_(std::move(scene)) {}

namespace {
Plan arm_plan(ArmPlan p, const JacoKinematics& kin, const PlannerOptions& options) {
  Plan out{nullptr, Vector(p.features), PlanStatus::kLocallyOptimal, {}};
  switch (p.summary.status) {
    case PlannerSummary::Status::kConverged:
      break;
    case PlannerSummary::Status::kIterationLimit:
      out.status = PlanStatus::kNotConverged;
      out.message = "stopped at an iteration limit after " + std::to_string(p.summary.iterations) +
                    " convex subproblems (constraints satisfied)";
      break;
    case PlannerSummary::Status::kInfeasible:
      out.status = PlanStatus::kInfeasible;
      out.message = "a clearance is violated by " + std::to_string(p.summary.max_violation) + " m (tolerance " +
                    std::to_string(options.constraint_tolerance) + " m)";
      break;
  }
  out.trajectory = std::make_shared<ArmTrajectory>(std::move(p.waypoints), kin, p.summary);
  return out;
}
}  // namespace

Plan ArmEnvironment::plan(const Vector& theta, PlannerWorkspace*) const {
  check_in_box(
      theta, Box{Vector::Constant(kNumFeatures, spec_->weight_min), Vector::Constant(kNumFeatures, spec_->weight_max)},
      "arm plan: weights");
  return arm_plan(plan_trajectory(*kin_, scene_, theta, spec_->planner), *kin_, spec_->planner);
}

Plan ArmEnvironment::plan_from(const Vector& theta, const Trajectory& start, PlannerWorkspace*) const {
  check_in_box(
      theta, Box{Vector::Constant(kNumFeatures, spec_->weight_min), Vector::Constant(kNumFeatures, spec_->weight_max)},
      "arm plan: weights");
  const auto* t = dynamic_cast<const ArmTrajectory*>(&start);
  if (!t) throw InputError("arm plan: start trajectory: expected an arm trajectory");
  return arm_plan(refine_trajectory(*kin_, scene_, theta, spec_->planner, t->waypoints()), *kin_, spec_->planner);
}

double ArmEnvironment::fixed_reward(const Trajectory& t) const {
  const auto& w = dynamic_cast<const ArmTrajectory&>(t).waypoints();
  double smooth = 0;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) smooth += (w[i + 1] - w[i]).squaredNorm();
  return -spec_->planner.smoothness_weight * smooth;
}

bool ArmEnvironment::concurrent_planning() const {
  const PlannerOptions& p = spec_->planner;
  return p.method == PlannerOptions::Method::kSco && p.qp_solver == PlannerOptions::QpSolver::kInteriorPoint;
}

Vector ArmEnvironment::features(const Trajectory& t) const {
  return trajectory_features(*kin_, scene_, spec_->planner.features, dynamic_cast<const ArmTrajectory&>(t).waypoints());
}

double ArmEnvironment::distance(const Trajectory& a, const Trajectory& b) const {
  // Mean distance between corresponding end-effector waypoints.
  const auto& ea = dynamic_cast<const ArmTrajectory&>(a).end_effector();
  const auto& eb = dynamic_cast<const ArmTrajectory&>(b).end_effector();
  IRD_CHECK(ea.size() == eb.size(), "trajectories of one environment have one length");
  double s = 0;
  for (std::size_t t = 0; t < ea.size(); ++t) s += (ea[t] - eb[t]).norm();
  return ea.empty() ? 0 : s / static_cast<double>(ea.size());
}

std::shared_ptr<const Trajectory> ArmEnvironment::parse_trajectory(const json& j, const std::string& where) const {
  ObjectReader r(j, where);
  const json& w = require_array(r.required("waypoints"), r.path("waypoints"));
  // Derived fields are recomputed from the waypoints, not trusted.
  r.optional("end_effector");
  r.optional("frames");
  PlannerSummary summary;
  if (const json* p = r.optional("planner")) {
    ObjectReader pr(*p, r.path("planner"));
    std::string status = pr.string("status");
    summary.status = status == "converged"         ? PlannerSummary::Status::kConverged
                     : status == "iteration_limit" ? PlannerSummary::Status::kIterationLimit
                     : status == "infeasible"      ? PlannerSummary::Status::kInfeasible
                                                   : throw InputError(pr.path("status") + ": unknown planner status");
    summary.iterations = static_cast<int>(pr.integer("iterations", 0, 1 << 30));
    summary.objective = pr.number("objective");
    summary.max_violation = pr.number("max_violation");
    pr.finish();
  }
  r.finish();
  if (static_cast<int>(w.size()) != spec_->planner.waypoints)
    throw InputError(r.path("waypoints") + ": expected " + std::to_string(spec_->planner.waypoints) + " waypoints");
  std::vector<Config> qs;
  for (std::size_t t = 0; t < w.size(); ++t)
    qs.push_back(require_vector(w[t], r.path("waypoints") + "[" + std::to_string(t) + "]", kDof));
  return std::make_shared<ArmTrajectory>(std::move(qs), *kin_, summary);
}

json ArmEnvironment::to_json() const { return scene_json(scene_); }

// ---------------------------------------------------------------------------------------------
ArmDomain::ArmDomain(ArmSpec spec, const std::string& where) {
  spec.validate(where);
  kin_ = std::make_shared<const JacoKinematics>();
  spec_ = std::make_shared<const ArmSpec>(std::move(spec));
  for (const char* n : arm::feature_names()) names_.emplace_back(n);
  box_ = Box{Vector::Constant(kNumFeatures, spec_->weight_min), Vector::Constant(kNumFeatures, spec_->weight_max)};
}

std::unique_ptr<Environment> ArmDomain::random_environment(Rng& rng, const std::string& name) const {
  return std::make_unique<ArmEnvironment>(kin_, spec_, random_scene(rng, name, *kin_));
}

std::unique_ptr<Environment> ArmDomain::parse_environment(const json& j, const std::string& where) const {
  return std::make_unique<ArmEnvironment>(kin_, spec_, parse_scene(j, where, *kin_));
}

json ArmDomain::to_json() const {
  json j = {{"kind", "arm"}};
  write_fields(j, *spec_);
  return j;
}

json ArmDomain::problem_json() const {
  json j = to_json();
  // How the optimiser searches, not what it optimises or which plans are valid: feasibility is
  // the final dense check at kDenseSubsteps (collision_substeps only guides the search).
  // A planner field not listed here counts as part of the problem (a reference is refused).
  for (const char* search :
       {"method",          "qp_solver",         "collision_substeps",     "initial_penalty",
        "penalty_growth",  "check_distance",    "max_penalty_iterations", "max_convexify_iterations",
        "initial_trust",   "min_trust",         "improve_ratio",          "solver_tolerance",
        "tolerance",       "restarts",          "exploration_starts",     "infeasible_restarts",
        "via_starts",      "start_threads",     "restart_noise",          "seed",
        "qp_tolerance",    "screen_iterations", "screen_waypoints",       "screen_keep",
        "screen_restarts", "race_iterations",   "race_waypoints"})
    j["planner"].erase(search);
  return j;
}

ArmSpec ArmDomain::parse_spec(const json& j, const std::string& where) {
  ArmSpec s;
  ObjectReader r(j, where);
  if (r.string("kind") != "arm") throw InputError(r.path("kind") + ": expected \"arm\"");
  read_fields(r, s);
  r.finish();
  s.validate(where);
  return s;
}

}  // namespace ird::arm
