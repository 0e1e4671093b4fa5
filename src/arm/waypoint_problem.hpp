// Internal to the arm planner: the trajectory problem at the waypoints (its values, features
// and per-object clearances, with gradients), one optimisation attempt's result, and the
// whole-problem method on Ipopt (nlp_planner.cpp, built only with Ipopt).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "ird/arm/collision.hpp"
#include "ird/arm/features.hpp"
#include "ird/arm/kinematics.hpp"
#include "ird/arm/planner.hpp"
#include "ird/arm/scene.hpp"

namespace ird::arm::detail {

using Eigen::VectorXd;

// The problem at one trajectory: values, and (optionally) first-order information.
// Interior waypoints 1..T−2 are the variables x (7 per waypoint); constraint rows are
// (interior waypoint, object) pairs, each the smallest clearance over the arm's capsules.
struct Evaluation {
  double smooth = 0;                                                            // Σ |q_{t+1} − q_t|²
  FeatureVec phi;                                                               // Σ_t φ(q_t)
  double reward = 0;                                                            // θ·φ
  VectorXd reward_grad;                                                         // d(θ·φ)/dx
  VectorXd clearance;                                                           // per row
  Eigen::Matrix<double, Eigen::Dynamic, kDof, Eigen::RowMajor> clearance_grad;  // d clearance / d q_t
  double violation_sum = 0;                                                     // Σ max(0, margin − clearance)
  double max_violation = 0;
};

class Problem {
 public:
  Problem(const JacoKinematics& kin, const Scene& scene, const Vector& theta, const PlannerOptions& o)
      : kin_(kin), scene_(scene), theta_(theta), o_(o), interior_(o.waypoints - 2) {}

  int num_vars() const { return interior_ * kDof; }
  int num_rows() const { return interior_ * kNumObjects; }
  const PlannerOptions& options() const { return o_; }

  Config waypoint(const VectorXd& x, int t) const {
    if (t == 0) return scene_.start;
    if (t == o_.waypoints - 1) return scene_.goal;
    return x.segment<kDof>((t - 1) * kDof);
  }

  void evaluate(const VectorXd& x, bool gradients, Evaluation& e) {
    const int n = num_vars(), T = o_.waypoints;
    e.smooth = 0;
    for (int t = 0; t + 1 < T; ++t) e.smooth += (waypoint(x, t + 1) - waypoint(x, t)).squaredNorm();
    e.phi.setZero();
    e.clearance.resize(num_rows());
    if (gradients) {
      e.reward_grad.setZero(n);
      e.clearance_grad.setZero(num_rows(), kDof);
    }
    e.violation_sum = e.max_violation = 0;
    FeatureVec phi;
    FeatureJacobian dphi;
    for (int t = 0; t < T; ++t) {
      const Config q = waypoint(x, t);
      kin_.forward(q, data_);
      const bool interior = t > 0 && t < T - 1;
      waypoint_features(kin_, scene_, o_.features, data_, phi, gradients && interior ? &dphi : nullptr);
      e.phi += phi;
      if (!interior) continue;
      if (gradients) e.reward_grad.segment<kDof>((t - 1) * kDof) = dphi.transpose() * theta_;
      // Smallest clearance per object over the arm's capsules, with its gradient.
      for (int obj = 0; obj < kNumObjects; ++obj) {
        double best = std::numeric_limits<double>::infinity();
        Vec3 best_link = Vec3::Zero(), best_object = Vec3::Zero();
        int best_frame = 0;
        for (const LinkCapsule& c : kin_.capsules()) {
          const Eigen::Isometry3d& f = data_.frame[c.frame];
          Vec3 on_link, on_object;
          double d = arm::clearance(f * c.a, f * c.b, c.radius, scene_, static_cast<Object>(obj), &on_link, &on_object);
          if (d < best) best = d, best_link = on_link, best_object = on_object, best_frame = c.frame;
        }
        const int row = (t - 1) * kNumObjects + obj;
        e.clearance[row] = best;
        double v = std::max(0.0, o_.margin - best);
        e.violation_sum += v;
        e.max_violation = std::max(e.max_violation, v);
        if (gradients) {
          Vec3 dir = best_link - best_object;
          double len = dir.norm();
          // Degenerate witness (core contact): push up out of the table, else away from the object.
          if (len < 1e-12) dir = Vec3::UnitZ(), len = 1;
          kin_.point_jacobian(data_, best_frame, best_link, jac_);
          e.clearance_grad.row(row) = (dir / len).transpose() * jac_;
        }
      }
    }
    e.reward = theta_.dot(e.phi);
  }

  double merit(const Evaluation& e, double mu) const {
    return o_.smoothness_weight * e.smooth - e.reward + mu * e.violation_sum;
  }

 private:
  const JacoKinematics& kin_;
  const Scene& scene_;
  const Vector& theta_;
  const PlannerOptions& o_;
  const int interior_;
  KinematicsData data_;
  PointJacobian jac_;
};

struct Attempt {
  VectorXd x;
  Evaluation eval;           // features and smoothness at the waypoints
  double max_violation = 0;  // of the swept constraints (ScoModel), for either method
  int worst_row = -1;
  // The dense check (kDenseSubsteps), run where the swept constraints hold.
  SweepMinimum dense{-std::numeric_limits<double>::infinity(), 0, 0, 0};
  double clearance = -std::numeric_limits<double>::infinity();
  int iterations = 0;
  bool converged = false;
  double merit = 0;  // SCO: objective + initial penalty x swept violations (the screening's ranking)
};

/// Ipopt on the whole problem from one initial trajectory (`method: nlp`). Built without
/// Ipopt it throws std::logic_error: PlannerOptions::IsValid refuses `nlp` there first.
Attempt optimise_nlp(Problem& p, const JacoKinematics& kin, const VectorXd& x0);

}  // namespace ird::arm::detail
