#include "ird/arm/kinematics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

namespace ird::arm {
namespace {

constexpr double kPi = std::numbers::pi;

double deg(double d) { return d * kPi / 180.0; }

// A random configuration inside the joint limits (continuous joints in [−π, π]).
Config random_config(std::mt19937_64& rng, const JointLimits& l) {
  Config q;
  for (int j = 0; j < kDof; ++j) {
    const double lo = std::max(l.lower[j], -kPi), hi = std::min(l.upper[j], kPi);
    q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

Vec3 random_offset(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  return Vec3(u(rng), u(rng), u(rng));
}

// Joints 2, 4, 6 at π, the rest at 0: every link lined up along the base z axis.
Config straight_up() {
  Config q = Config::Zero();
  q[1] = q[3] = q[5] = kPi;
  return q;
}

TEST(Kinematics, StraightUpReachesSumOfLinkLengths) {
  // By hand: the links' lengths along the arm, base to end effector (docs/arm.md): base 0.15675,
  // shoulder 0.11875, two arm halves 0.205, forearm 0.2073, two wrist links 0.10375, hand 0.16.
  const double by_hand = 0.15675 + 0.11875 + 0.205 + 0.205 + 0.2073 + 0.10375 + 0.10375 + 0.16;
  EXPECT_NEAR(by_hand, 1.2603, 1e-12);

  JacoKinematics kin;
  KinematicsData data;
  kin.forward(straight_up(), data);
  const Vec3 ee = data.frame[kEndEffector].translation();
  EXPECT_LT(std::abs(ee.x()), 1e-3) << ee.transpose();
  // The URDF's two lateral offsets do not cancel: +0.0016 at the shoulder (joint 2) and −0.0114
  // at the elbow (joint 5) leave the wrist 9.8 mm off the base axis, along −y (Kinova's e2).
  EXPECT_NEAR(ee.y(), 0.0016 - 0.0114, 1e-9) << ee.transpose();
  EXPECT_NEAR(ee.z(), 1.2603, 5e-4) << ee.transpose();
  // The end effector's z axis points up.
  EXPECT_LT((data.frame[kEndEffector].linear().col(2) - Vec3::UnitZ()).norm(), 1e-12);
  // Every joint's origin lies on the way up, in order.
  for (int j = 1; j < kDof; ++j) EXPECT_GE(data.origin[j].z(), data.origin[j - 1].z() - 1e-12);
}

TEST(Kinematics, ZeroConfigurationFirstFrameByHand) {
  // Joint 1: 0.15675 m up, turned by π about y, so its z axis points down.
  JacoKinematics kin;
  KinematicsData data;
  kin.forward(Config::Zero(), data);
  EXPECT_TRUE(data.frame[0].isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(data.frame[1].translation().isApprox(Vec3(0, 0, 0.15675)));
  EXPECT_TRUE(data.frame[1].linear().isApprox(Eigen::Vector3d(-1, 1, -1).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE(data.axis[0].isApprox(Vec3(0, 0, -1)));
  // Joint origins as in the URDF: translation and fixed-axis rpy of the end-effector mount.
  const Eigen::Isometry3d& mount = kin.joint_origin(kDof);
  EXPECT_TRUE(mount.translation().isApprox(Vec3(0, 0, -0.16)));
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()) * Eigen::AngleAxisd(kPi, Vec3::UnitX())).toRotationMatrix();
  EXPECT_TRUE(mount.linear().isApprox(r));
}

TEST(Kinematics, PointJacobianMatchesFiniteDifferences) {
  JacoKinematics kin;
  std::mt19937_64 rng(7);
  KinematicsData data, plus, minus;
  PointJacobian jac;
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Config q = random_config(rng, kin.limits());
    kin.forward(q, data);
    for (int f = 1; f < kNumFrames; ++f) {
      // A point fixed in frame f, at a random offset from its origin.
      const Vec3 local = random_offset(rng);
      kin.point_jacobian(data, f, data.frame[f] * local, jac);
      for (int j = 0; j < kDof; ++j) {
        Config qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        kin.forward(qp, plus);
        kin.forward(qm, minus);
        const Vec3 fd = (plus.frame[f] * local - minus.frame[f] * local) / (2 * h);
        EXPECT_LT((jac.col(j) - fd).norm(), 1e-6) << "trial " << trial << " frame " << f << " joint " << j;
        if (j >= f) {
          EXPECT_EQ(jac.col(j).norm(), 0.0) << "frame " << f << " joint " << j;
        }
      }
    }
  }
}

TEST(Kinematics, BaseFrameJacobianIsZero) {
  JacoKinematics kin;
  KinematicsData data;
  kin.forward(straight_up(), data);
  PointJacobian jac;
  jac.setConstant(1.0);
  kin.point_jacobian(data, 0, Vec3(0.1, 0.2, 0.3), jac);
  EXPECT_EQ(jac.norm(), 0.0);
}

TEST(Kinematics, AxesAndOriginsAgreeWithFrames) {
  JacoKinematics kin;
  std::mt19937_64 rng(11);
  KinematicsData data;
  for (int trial = 0; trial < 20; ++trial) {
    kin.forward(random_config(rng, kin.limits()), data);
    for (int j = 0; j < kDof; ++j) {
      EXPECT_LT((data.axis[j] - data.frame[j + 1].linear().col(2)).norm(), 1e-12);
      EXPECT_LT((data.origin[j] - data.frame[j + 1].translation()).norm(), 1e-12);
    }
    // Every frame is a proper rigid transform.
    for (int f = 0; f < kNumFrames; ++f) {
      const Eigen::Matrix3d r = data.frame[f].linear();
      EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      EXPECT_EQ(data.frame[f].matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
    }
  }
}

TEST(Kinematics, LimitsAsInTheUrdf) {
  JacoKinematics kin;
  const JointLimits& l = kin.limits();
  EXPECT_DOUBLE_EQ(l.lower[1], deg(47));
  EXPECT_DOUBLE_EQ(l.upper[1], deg(313));
  EXPECT_DOUBLE_EQ(l.lower[3], deg(30));
  EXPECT_DOUBLE_EQ(l.upper[3], deg(330));
  EXPECT_DOUBLE_EQ(l.lower[5], deg(65));
  EXPECT_DOUBLE_EQ(l.upper[5], deg(295));
  for (int j : {0, 2, 4, 6}) {
    EXPECT_DOUBLE_EQ(l.lower[j], deg(-360)) << "joint " << j;
    EXPECT_DOUBLE_EQ(l.upper[j], deg(360)) << "joint " << j;
  }
  // The straight-up configuration is inside the limits.
  const Config q = straight_up();
  EXPECT_TRUE((q.array() >= l.lower.array()).all() && (q.array() <= l.upper.array()).all());
}

TEST(Kinematics, FirstJointRotatesAboutBaseVertical) {
  // Joint 1's axis is the base z axis pointing down (URDF rpy (0, π, 0)), so turning it by α
  // turns the end effector by α about −z, i.e. by −α about +z; the height is unchanged.
  JacoKinematics kin;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  KinematicsData data, turned;
  for (int trial = 0; trial < 50; ++trial) {
    const Config q = random_config(rng, kin.limits());
    const double alpha = angle(rng);
    Config q2 = q;
    q2[0] += alpha;
    kin.forward(q, data);
    kin.forward(q2, turned);
    const Vec3 expected = Eigen::AngleAxisd(alpha, -Vec3::UnitZ()) * data.frame[kEndEffector].translation();
    EXPECT_LT((turned.frame[kEndEffector].translation() - expected).norm(), 1e-12) << "trial " << trial;
    // Orientation turns the same way.
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(alpha, -Vec3::UnitZ()).toRotationMatrix() * data.frame[kEndEffector].linear();
    EXPECT_LT((turned.frame[kEndEffector].linear() - r).norm(), 1e-12) << "trial " << trial;
  }
}

TEST(Kinematics, CapsulesJoinConsecutiveFrameOrigins) {
  JacoKinematics kin;
  const auto& caps = kin.capsules();
  // Frames 1..7 then the hand on frame 7; radii as in docs/arm.md.
  const std::array<double, kNumCapsules> radii = {0.06, 0.06, 0.05, 0.05, 0.04, 0.04, 0.04, 0.05};
  for (int c = 0; c < kNumCapsules; ++c) {
    EXPECT_EQ(caps[c].frame, c < kDof ? c + 1 : kDof) << "capsule " << c;
    EXPECT_DOUBLE_EQ(caps[c].radius, radii[c]) << "capsule " << c;
  }
  EXPECT_TRUE(caps[kDof].b.isApprox(Vec3(0, 0, -0.16)));

  std::mt19937_64 rng(17);
  KinematicsData data;
  for (int trial = 0; trial < 20; ++trial) {
    kin.forward(random_config(rng, kin.limits()), data);
    for (const LinkCapsule& cap : caps) {
      // Segment from the capsule frame's origin to the next frame's (frame 8 for link 7 and hand).
      const Eigen::Isometry3d& t = data.frame[cap.frame];
      EXPECT_LT((t * cap.a - data.frame[cap.frame].translation()).norm(), 1e-12);
      EXPECT_LT((t * cap.b - data.frame[cap.frame + 1].translation()).norm(), 1e-12);
    }
  }
}

}  // namespace
}  // namespace ird::arm
