// Distances between the arm's link capsules and the scene's primitives. Everything here is
// allocation-free (fixed-size Eigen) so the planner can call it in its inner loop.
#include "ird/arm/scene.hpp"

#include <algorithm>
#include <cmath>

#include "convex_search.hpp"

namespace ird::arm {

namespace {

// Signed distance from p to a box: outside, the distance to the box; inside, minus the depth
// to the nearest face. `witness` gets the nearest point of the box (outside) or, inside, the
// point p − depth·n one depth further in (n the nearest face's outward normal), so that
// p − witness always points where the signed distance increases and |p − witness| equals
// |signed distance|.
double signed_box_distance(const Vec3& p, const AlignedBox& box, Vec3* witness) {
  const Vec3 rel = p - box.center;
  const Vec3 q = rel.cwiseAbs() - box.half_extent;  // > 0 on the axes where p is outside
  if ((q.array() > 0.0).any()) {
    const Vec3 nearest = p.cwiseMax(box.center - box.half_extent).cwiseMin(box.center + box.half_extent);
    if (witness) *witness = nearest;
    return (p - nearest).norm();
  }
  // Inside (or on the surface): the nearest face is the axis with the largest q (least depth).
  int axis = 0;
  q.maxCoeff(&axis);
  const double depth = -q[axis];
  if (witness) {
    Vec3 w = p;
    w[axis] += rel[axis] >= 0.0 ? -depth : depth;  // a point deeper in, so p − w points out
    *witness = w;
  }
  return -depth;
}

}  // namespace

// Closest points of segments p1–q1 and p2–q2 (Ericson, Real-Time Collision Detection, 5.1.9):
// the clamped solution, with degenerate (point) and parallel segments handled.
void closest_points_segments(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3& c1, Vec3& c2) {
  constexpr double kEps = 1e-14;
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) {
    // Both segments are points.
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      // General case; for parallel segments (denom ≈ 0) any s works: take s = 0.
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      // t outside [0, 1]: clamp it and recompute s for the clamped t.
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
}

double distance(const Vec3& p, const AlignedBox& b, Vec3* nearest) {
  // Clamping p into the box gives its nearest point (p itself when inside).
  const Vec3 n = p.cwiseMax(b.center - b.half_extent).cwiseMin(b.center + b.half_extent);
  if (nearest) *nearest = n;
  return (p - n).norm();
}

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b, Vec3* nearest) {
  // Project p on the line a–b and clamp the parameter to the segment.
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  const Vec3 n = a + t * ab;
  if (nearest) *nearest = n;
  return (p - n).norm();
}

double distance(const Vec3& p, const Capsule& c, Vec3* nearest) {
  // Distance to the axis minus the radius; inside the capsule the nearest point is p itself.
  Vec3 axis_point;
  const double d = distance_to_segment(p, c.a, c.b, &axis_point);
  if (d <= c.radius) {
    if (nearest) *nearest = p;
    return 0.0;
  }
  if (nearest) *nearest = axis_point + (c.radius / d) * (p - axis_point);
  return d - c.radius;
}

double clearance(const Vec3& a, const Vec3& b, double r, const Scene& s, Object o, Vec3* on_link, Vec3* on_object) {
  Vec3 link_point, object_point;
  double d = 0.0;
  switch (o) {
    case kTable: {
      // A segment wholly above the top within the footprint (the common case): the signed
      // distance is the height above the top, smallest at the lower end (the end the search
      // below picks too, the start winning ties).
      const AlignedBox& box = s.table;
      auto above = [&](const Vec3& p) {
        return p.z() > box.top() && std::abs(p.x() - box.center.x()) <= box.half_extent.x() &&
               std::abs(p.y() - box.center.y()) <= box.half_extent.y();
      };
      if (above(a) && above(b)) {
        link_point = a.z() <= b.z() ? a : b;
        object_point = Vec3(link_point.x(), link_point.y(), box.top());
        d = link_point.z() - box.top() - r;
        break;
      }
      // Signed distance from a point of the segment to the box is convex along the segment.
      const Vec3 ab = b - a;
      const double t =
          detail::minimise_convex([&](double x) { return signed_box_distance(a + x * ab, s.table, nullptr); });
      link_point = a + t * ab;
      d = signed_box_distance(link_point, s.table, &object_point) - r;
      break;
    }
    case kVase:
    case kTorso: {
      // Closest points of the two axes; the radii come off the distance between them.
      const Capsule& c = o == kVase ? s.vase : s.torso;
      closest_points_segments(a, b, c.a, c.b, link_point, object_point);
      d = (link_point - object_point).norm() - r - c.radius;
      break;
    }
    case kHead: {
      // The point of the segment nearest to the sphere's centre.
      object_point = s.head.center;
      d = distance_to_segment(object_point, a, b, &link_point) - r - s.head.radius;
      break;
    }
    case kNumObjects:
      IRD_CHECK(false, "clearance: kNumObjects is not an object");
  }
  if (on_link) *on_link = link_point;
  if (on_object) *on_object = object_point;
  return d;
}

}  // namespace ird::arm
