// The BVH against brute force: the same nearest hit for every ray, and walking the hits visits each surface along
// the ray once, in (distance, triangle) order.
#include "renderer/reference/bvh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace glint::reference {
namespace {

std::vector<BvhTriangle> random_triangles(std::mt19937& random, int count) {
  std::uniform_real_distribution<double> position(-10.0, 10.0), offset(-1.0, 1.0);
  std::vector<BvhTriangle> triangles;
  for (int i = 0; i < count; ++i) {
    const glm::dvec3 centre(position(random), position(random), position(random));
    triangles.push_back({centre + glm::dvec3(offset(random), offset(random), offset(random)),
                         centre + glm::dvec3(offset(random), offset(random), offset(random)),
                         centre + glm::dvec3(offset(random), offset(random), offset(random))});
  }
  return triangles;
}

Ray random_ray(std::mt19937& random) {
  std::uniform_real_distribution<double> position(-12.0, 12.0), direction(-1.0, 1.0);
  Ray ray;
  ray.origin = {position(random), position(random), position(random)};
  ray.direction = {direction(random), direction(random), direction(random)};
  return ray;
}

// Every hit of the ray, sorted as the BVH orders them.
std::vector<Hit> all_hits(const std::vector<BvhTriangle>& triangles, const Ray& ray) {
  std::vector<Hit> hits;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (std::optional<Hit> hit = intersect(ray, triangles[i])) {
      hit->triangle = static_cast<std::uint32_t>(i);
      hits.push_back(*hit);
    }
  }
  std::sort(hits.begin(), hits.end(),
            [](const Hit& a, const Hit& b) { return a.t < b.t || (a.t == b.t && a.triangle < b.triangle); });
  return hits;
}

TEST(Bvh, WalksEveryHitInOrderLikeBruteForce) {
  std::mt19937 random(7);
  const std::vector<BvhTriangle> triangles = random_triangles(random, 2000);
  const Bvh bvh(triangles);
  EXPECT_GT(bvh.node_count(), 2000u / 4);
  const auto everything = [](const Hit&) { return true; };
  int rays_with_hits = 0;
  for (int r = 0; r < 300; ++r) {
    const Ray ray = random_ray(random);
    const std::vector<Hit> expected = all_hits(triangles, ray);
    std::vector<std::uint32_t> walked;
    for (std::optional<Hit> hit = bvh.next_hit(ray, nullptr, everything); hit;
         hit = bvh.next_hit(ray, &*hit, everything)) {
      walked.push_back(hit->triangle);
      ASSERT_LE(walked.size(), expected.size()) << "ray " << r << " visits a surface twice";
    }
    ASSERT_EQ(walked.size(), expected.size()) << "ray " << r;
    for (std::size_t i = 0; i < walked.size(); ++i) EXPECT_EQ(walked[i], expected[i].triangle) << "ray " << r;
    rays_with_hits += expected.empty() ? 0 : 1;
  }
  EXPECT_GT(rays_with_hits, 50);
}

TEST(Bvh, CoplanarTrianglesGoToTheFirstAndAcceptFilters) {
  // Two copies of one triangle: the GL's strict depth test keeps the one drawn first, and so does the order.
  const BvhTriangle triangle{{-1, -1, -5}, {1, -1, -5}, {0, 1, -5}};
  const Bvh bvh({triangle, triangle});
  Ray ray;
  ray.origin = glm::dvec3(0.0);
  ray.direction = {0.0, 0.0, -1.0};
  const std::optional<Hit> first = bvh.next_hit(ray, nullptr, [](const Hit&) { return true; });
  ASSERT_TRUE(first);
  EXPECT_EQ(first->triangle, 0u);
  EXPECT_DOUBLE_EQ(first->t, 5.0);
  EXPECT_TRUE(first->front_facing) << "counter-clockwise seen from the origin";
  const std::optional<Hit> second = bvh.next_hit(ray, &*first, [](const Hit&) { return true; });
  ASSERT_TRUE(second);
  EXPECT_EQ(second->triangle, 1u);
  EXPECT_FALSE(bvh.next_hit(ray, &*second, [](const Hit&) { return true; }));
  const std::optional<Hit> filtered = bvh.next_hit(ray, nullptr, [](const Hit& hit) { return hit.triangle == 1; });
  ASSERT_TRUE(filtered);
  EXPECT_EQ(filtered->triangle, 1u);
  ray.t_max = 4.0;
  EXPECT_FALSE(bvh.next_hit(ray, nullptr, [](const Hit&) { return true; })) << "beyond t_max";
}

TEST(Bvh, ARayThroughASharedEdgeHitsASurface) {
  // The quad [-1,1]^2 at z = -1 as two triangles; rays through their diagonal must not slip between them.
  const Bvh bvh({{{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}}, {{-1, -1, -1}, {1, 1, -1}, {-1, 1, -1}}});
  for (int i = 0; i <= 100; ++i) {
    const double s = -0.99 + 1.98 * i / 100.0;
    Ray ray;
    ray.origin = glm::dvec3(0.0);
    ray.direction = {s, s, -1.0};
    EXPECT_TRUE(bvh.next_hit(ray, nullptr, [](const Hit&) { return true; })) << "s = " << s;
  }
}

}  // namespace
}  // namespace glint::reference
