#pragma once
// A bounding volume hierarchy over triangles in double precision, for the reference engine's rays
// (docs/dev/reference.md, "Rays"). Hits are ordered by (distance, triangle index), so that the nearest of two coplanar
// triangles is the one drawn first, as the GL's strict depth test keeps it, and walking the hits one after another
// visits every surface along a ray exactly once, in a fixed order.
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <optional>
#include <vector>

namespace glint::reference {

struct BvhTriangle {
  glm::dvec3 p0, p1, p2;
};

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;  // not necessarily unit: t is measured in its lengths
  double t_min = 0.0;
  double t_max = 1e300;
};

struct Hit {
  double t = 0.0;
  double b1 = 0.0, b2 = 0.0;  // barycentric weights of p1 and p2; p0's is 1 - b1 - b2
  std::uint32_t triangle = 0;
  bool front_facing = false;  // counter-clockwise as the ray sees it
};

class Bvh {
 public:
  explicit Bvh(std::vector<BvhTriangle> triangles);

  // The first hit along the ray after `after` in (t, triangle) order (the first of all without it) for which
  // `accept` holds; nothing when there is none within [t_min, t_max]. `accept` sees every candidate, so culling and
  // alpha tests belong there.
  std::optional<Hit> next_hit(const Ray& ray, const Hit* after, const std::function<bool(const Hit&)>& accept) const;

  const BvhTriangle& triangle(std::uint32_t index) const { return triangles_[index]; }
  std::size_t size() const { return triangles_.size(); }
  std::size_t node_count() const { return nodes_.size(); }

 private:
  struct Node {
    glm::dvec3 low, high;
    std::uint32_t first = 0;  // leaf: first index into order_; inner: the right child (the left one follows)
    std::uint32_t count = 0;  // triangles in a leaf; 0 for an inner node
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count, int depth);

  std::vector<BvhTriangle> triangles_;
  std::vector<std::uint32_t> order_;  // triangle indices, grouped by leaf
  std::vector<Node> nodes_;
};

// Möller and Trumbore's test in double, edges inclusive so that a ray through a shared edge hits both triangles
// rather than neither. Returns t and the barycentrics; nothing for a miss or a ray in the triangle's plane.
std::optional<Hit> intersect(const Ray& ray, const BvhTriangle& triangle);

}  // namespace glint::reference
