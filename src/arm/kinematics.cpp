// Jaco 2 (j2s7s300) forward kinematics and point Jacobians; numbers from Kinova's URDF
// kinova_description/urdf/j2s7s300.xacro, tabulated in docs/arm.md ("Kinematics").
#include "ird/arm/kinematics.hpp"

#include <cmath>
#include <numbers>

#include "ird/core/common.hpp"

namespace ird::arm {

namespace {

constexpr double kPi = std::numbers::pi;

/// A URDF <origin xyz rpy>: translation (m) and fixed-axis roll-pitch-yaw (rad).
struct UrdfOrigin {
  double x, y, z;
  double roll, pitch, yaw;
};

/// Joint origins 1..7 (parent to child) and the end-effector mount on link 7.
constexpr std::array<UrdfOrigin, kDof + 1> kOrigins = {{
    {0, 0, 0.15675, 0, kPi, 0},               // joint 1: base → link 1
    {0, 0.0016, -0.11875, -kPi / 2, 0, kPi},  // joint 2: link 1 → link 2
    {0, -0.205, 0, -kPi / 2, 0, 0},           // joint 3: link 2 → link 3
    {0, 0, -0.205, kPi / 2, 0, kPi},          // joint 4: link 3 → link 4
    {0, 0.2073, -0.0114, -kPi / 2, 0, kPi},   // joint 5: link 4 → link 5
    {0, 0, -0.10375, kPi / 2, 0, kPi},        // joint 6: link 5 → link 6
    {0, 0.10375, 0, -kPi / 2, 0, kPi},        // joint 7: link 6 → link 7
    {0, 0, -0.16, kPi, 0, kPi / 2},           // end effector, fixed to link 7
}};

/// Capsule radii (m) of the segments of frames 1..7, then of the hand.
constexpr std::array<double, kNumCapsules> kRadii = {0.06, 0.06, 0.05, 0.05, 0.04, 0.04, 0.04, 0.05};

/// Joint-limited joints (0-based index) and their URDF range in degrees.
struct DegreeLimit {
  int joint;
  double lower, upper;
};
constexpr std::array<DegreeLimit, 3> kLimitedJoints = {{{1, 47, 313}, {3, 30, 330}, {5, 65, 295}}};

double radians(double degrees) { return degrees * kPi / 180.0; }

Eigen::Isometry3d to_isometry(const UrdfOrigin& o) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // URDF rpy: R = Rz(yaw) · Ry(pitch) · Rx(roll).
  t.linear() = (Eigen::AngleAxisd(o.yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(o.pitch, Vec3::UnitY()) *
                Eigen::AngleAxisd(o.roll, Vec3::UnitX()))
                   .toRotationMatrix();
  t.translation() = Vec3(o.x, o.y, o.z);
  return t;
}

}  // namespace

JacoKinematics::JacoKinematics() {
  // Fixed transforms of the 7 joints and the end-effector mount.
  for (int j = 0; j <= kDof; ++j) joint_origin_[j] = to_isometry(kOrigins[j]);

  // Limits: ±2π for the continuous joints, the URDF's range for joints 2, 4, 6.
  limits_.lower.setConstant(-2 * kPi);
  limits_.upper.setConstant(2 * kPi);
  for (const DegreeLimit& l : kLimitedJoints) {
    limits_.lower[l.joint] = radians(l.lower);
    limits_.upper[l.joint] = radians(l.upper);
  }

  // Capsules: frame i (1..7) from its origin to the next joint's (or the mount's) origin,
  // then the hand from link 7's origin to the end-effector point.
  for (int i = 0; i < kDof; ++i)
    capsules_[i] = LinkCapsule{i + 1, Vec3::Zero(), joint_origin_[i + 1].translation(), kRadii[i]};
  capsules_[kDof] = LinkCapsule{kDof, Vec3::Zero(), joint_origin_[kDof].translation(), kRadii[kDof]};
}

void JacoKinematics::forward(const Config& q, KinematicsData& data) const {
  data.frame[0].setIdentity();
  for (int j = 0; j < kDof; ++j) {
    // frame j+1 = frame j · origin_j · Rz(q_j); Rz only mixes the first two columns.
    const Eigen::Isometry3d& o = joint_origin_[j];
    const Eigen::Isometry3d& parent = data.frame[j];
    Eigen::Isometry3d& child = data.frame[j + 1];
    const Eigen::Matrix3d r = parent.linear() * o.linear();
    const double c = std::cos(q[j]), s = std::sin(q[j]);
    child.linear().col(0) = c * r.col(0) + s * r.col(1);
    child.linear().col(1) = c * r.col(1) - s * r.col(0);
    child.linear().col(2) = r.col(2);
    child.translation() = parent.translation() + parent.linear() * o.translation();
    child.makeAffine();
    // Joint j's axis and position in the world.
    data.axis[j] = r.col(2);
    data.origin[j] = child.translation();
  }
  // The end effector, fixed to link 7.
  data.frame[kEndEffector] = data.frame[kDof] * joint_origin_[kDof];
}

void JacoKinematics::point_jacobian(const KinematicsData& data, int frame, const Vec3& p,
                                    PointJacobian& jacobian) const {
  IRD_CHECK(frame >= 0 && frame < kNumFrames, "point_jacobian: frame out of range 0..8");
  // Frame f moves with joints 0..f-1 (the end effector with all 7): column j = axis_j × (p − o_j).
  const int moving = frame < kDof ? frame : kDof;
  for (int j = 0; j < moving; ++j) jacobian.col(j) = data.axis[j].cross(p - data.origin[j]);
  for (int j = moving; j < kDof; ++j) jacobian.col(j).setZero();
}

}  // namespace ird::arm
