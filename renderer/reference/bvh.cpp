#include "renderer/reference/bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace glint::reference {
namespace {

constexpr std::uint32_t leaf_size = 4;
constexpr int max_depth = 60;

// Whether hit a comes before hit b along the ray.
bool before(const Hit& a, const Hit& b) {
  return a.t < b.t || (a.t == b.t && a.triangle < b.triangle);
}

// The slab test; the entry distance, or nothing when the ray misses the box within [t_min, t_max].
std::optional<double> enter_box(const Ray& ray, const glm::dvec3& inverse, const glm::dvec3& low,
                                const glm::dvec3& high, double t_max) {
  double near = ray.t_min, far = t_max;
  for (int axis = 0; axis < 3; ++axis) {
    double t0 = (low[axis] - ray.origin[axis]) * inverse[axis];
    double t1 = (high[axis] - ray.origin[axis]) * inverse[axis];
    if (std::isnan(t0) || std::isnan(t1)) {  // 0 * inf: the ray lies in the slab's boundary plane
      if (ray.origin[axis] < low[axis] || ray.origin[axis] > high[axis]) return std::nullopt;
      continue;
    }
    if (t0 > t1) std::swap(t0, t1);
    near = std::max(near, t0);
    far = std::min(far, t1);
    if (near > far) return std::nullopt;
  }
  return near;
}

}  // namespace

std::optional<Hit> intersect(const Ray& ray, const BvhTriangle& triangle) {
  const glm::dvec3 e1 = triangle.p1 - triangle.p0;
  const glm::dvec3 e2 = triangle.p2 - triangle.p0;
  const glm::dvec3 p = glm::cross(ray.direction, e2);
  const double det = glm::dot(e1, p);
  if (det == 0.0 || !std::isfinite(det)) return std::nullopt;
  const double inverse = 1.0 / det;
  const glm::dvec3 s = ray.origin - triangle.p0;
  const double b1 = glm::dot(s, p) * inverse;
  if (!(b1 >= 0.0 && b1 <= 1.0)) return std::nullopt;
  const glm::dvec3 q = glm::cross(s, e1);
  const double b2 = glm::dot(ray.direction, q) * inverse;
  if (!(b2 >= 0.0 && b1 + b2 <= 1.0)) return std::nullopt;
  const double t = glm::dot(e2, q) * inverse;
  if (!(t >= ray.t_min && t <= ray.t_max)) return std::nullopt;
  Hit hit;
  hit.t = t;
  hit.b1 = b1;
  hit.b2 = b2;
  // det = -dot(direction, cross(e1, e2)): positive where the ray meets the counter-clockwise side.
  hit.front_facing = det > 0.0;
  return hit;
}

Bvh::Bvh(std::vector<BvhTriangle> triangles) : triangles_(std::move(triangles)) {
  order_.resize(triangles_.size());
  std::iota(order_.begin(), order_.end(), 0u);
  nodes_.reserve(2 * triangles_.size() / leaf_size + 1);
  if (!triangles_.empty()) build(0, static_cast<std::uint32_t>(triangles_.size()), 0);
}

// Splits at the median centroid along the box's longest axis: not the cheapest tree to trace, but a balanced one
// built in O(n log n), whatever the input.
std::uint32_t Bvh::build(std::uint32_t first, std::uint32_t count, int depth) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  glm::dvec3 low(std::numeric_limits<double>::infinity()), high(-std::numeric_limits<double>::infinity());
  glm::dvec3 centroid_low = low, centroid_high = high;
  for (std::uint32_t i = first; i < first + count; ++i) {
    const BvhTriangle& t = triangles_[order_[i]];
    low = glm::min(glm::min(low, t.p0), glm::min(t.p1, t.p2));
    high = glm::max(glm::max(high, t.p0), glm::max(t.p1, t.p2));
    const glm::dvec3 centroid = (t.p0 + t.p1 + t.p2) / 3.0;
    centroid_low = glm::min(centroid_low, centroid);
    centroid_high = glm::max(centroid_high, centroid);
  }
  nodes_[index].low = low;
  nodes_[index].high = high;
  const glm::dvec3 extent = centroid_high - centroid_low;
  if (count <= leaf_size || depth >= max_depth || !(glm::max(extent.x, glm::max(extent.y, extent.z)) > 0.0)) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  const std::uint32_t half = count / 2;
  const auto centroid_on_axis = [this, axis](std::uint32_t triangle) {
    const BvhTriangle& t = triangles_[triangle];
    return t.p0[axis] + t.p1[axis] + t.p2[axis];
  };
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](std::uint32_t a, std::uint32_t b) { return centroid_on_axis(a) < centroid_on_axis(b); });
  build(first, half, depth + 1);
  const std::uint32_t right = build(first + half, count - half, depth + 1);
  nodes_[index].first = right;
  return index;
}

std::optional<Hit> Bvh::next_hit(const Ray& ray, const Hit* after,
                                 const std::function<bool(const Hit&)>& accept) const {
  if (nodes_.empty()) return std::nullopt;
  const glm::dvec3 inverse = 1.0 / ray.direction;
  std::optional<Hit> best;
  Ray clipped = ray;
  if (after) clipped.t_min = std::max(clipped.t_min, after->t);
  std::uint32_t stack[2 * max_depth + 4];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const double t_max = best ? best->t : clipped.t_max;
    if (!enter_box(clipped, inverse, node.low, node.high, t_max)) continue;
    if (node.count == 0) {
      const std::uint32_t left = static_cast<std::uint32_t>(&node - nodes_.data()) + 1;
      stack[top++] = node.first;
      stack[top++] = left;  // the left child first: no ordering by distance, the boxes are cheap here
      continue;
    }
    for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
      std::optional<Hit> hit = intersect(clipped, triangles_[order_[i]]);
      if (!hit) continue;
      hit->triangle = order_[i];
      if (after && !before(*after, *hit)) continue;
      if (best && !before(*hit, *best)) continue;
      if (!accept(*hit)) continue;
      best = hit;
    }
  }
  return best;
}

}  // namespace glint::reference
