// The pass writer both engines share: scene units, the world offset added last in double, normals in either space,
// the background left where nothing was sampled.
#include "renderer/shading/pass_samples.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>

namespace glint {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

TEST(PassWriter, DepthAndDistanceAreInSceneUnits) {
  FramePasses passes(2, 1, std::vector<PassKind>{PassKind::depth, PassKind::distance}, infinity);
  const double unit = 2.0;  // view space measured in units of 2 scene units
  const PassWriter writer(passes, glm::dmat4(1.0), unit, NormalSpace::world, infinity);
  PassSample sample;
  sample.covered = true;
  sample.view_position = {3.0, 0.0, -4.0};
  writer.write(0, sample);
  EXPECT_EQ(passes.find(PassKind::depth)->values[0], 8.0f);
  EXPECT_EQ(passes.find(PassKind::distance)->values[0], 10.0f);
  EXPECT_TRUE(std::isinf(passes.find(PassKind::depth)->values[1])) << "pixel 1 was never written";
  sample.covered = false;
  passes.find(PassKind::distance)->values[1] = 5.0f;  // what a buffer reused from the last frame holds
  writer.write(1, sample);
  EXPECT_TRUE(std::isinf(passes.find(PassKind::distance)->values[1])) << "an uncovered sample writes the background";
}

TEST(PassWriter, PositionIsOffsetToTheWorldInDouble) {
  // An eye far from the origin: the view-space position is small, the world one large.
  const glm::dvec3 eye{1e6, -3e6, 2.0};
  const glm::dmat4 view = glm::lookAt(eye, eye + glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0));
  FramePasses passes(1, 1, std::vector<PassKind>{PassKind::position}, infinity);
  const PassWriter writer(passes, view, 1.0, NormalSpace::world, infinity);
  PassSample sample;
  sample.covered = true;
  sample.view_position = {0.1, 0.2, -5.0};
  writer.write(0, sample);
  const std::vector<float>& p = passes.find(PassKind::position)->values;
  // One rounding of the exact world coordinate: what a float can hold of it, no more error than that.
  EXPECT_EQ(p[0], static_cast<float>(1e6 + 0.1));
  EXPECT_EQ(p[1], static_cast<float>(-3e6 + 0.2));
  EXPECT_EQ(p[2], static_cast<float>(2.0 - 5.0));
}

TEST(PassWriter, NormalsInWorldOrViewSpace) {
  // A camera turned 90 degrees about y: view -z is world -x.
  const glm::dmat4 view = glm::lookAt(glm::dvec3(0.0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0));
  PassSample sample;
  sample.covered = true;
  sample.normal = {0.0, 0.0, 1.0};  // towards the eye
  sample.geometric_normal = {0.0, 1.0, 0.0};
  for (const NormalSpace space : {NormalSpace::world, NormalSpace::view}) {
    FramePasses passes(1, 1, std::vector<PassKind>{PassKind::normal, PassKind::geometric_normal}, infinity);
    const PassWriter writer(passes, view * glm::dmat4(glm::dmat3(0.5)), 1.0, space, infinity);  // scaled views too
    writer.write(0, sample);
    const std::vector<float>& n = passes.find(PassKind::normal)->values;
    const std::vector<float>& g = passes.find(PassKind::geometric_normal)->values;
    if (space == NormalSpace::world) {
      EXPECT_NEAR(n[0], 1.0, 1e-7);
      EXPECT_NEAR(n[2], 0.0, 1e-7);
      EXPECT_NEAR(std::hypot(n[0], n[1], n[2]), 1.0, 1e-7) << "unit, whatever the view's scale";
    } else {
      EXPECT_EQ(n[2], 1.0f);
    }
    EXPECT_NEAR(g[1], 1.0, 1e-7);
  }
}

TEST(PassWriter, IdsUvAlbedoAndCoverage) {
  FramePasses passes(1, 1,
                     std::vector<PassKind>{PassKind::instance_id, PassKind::material_id, PassKind::mesh_id,
                                           PassKind::uv, PassKind::albedo, PassKind::coverage},
                     infinity);
  const PassWriter writer(passes, glm::dmat4(1.0), 1.0, NormalSpace::world, infinity);
  EXPECT_TRUE(writer.wants_samples());
  EXPECT_TRUE(writer.wants_albedo_or_coverage());
  PassSample sample;
  sample.covered = true;
  sample.uv = {0.25, 0.75};
  sample.instance_id = 7;
  sample.material_id = 3;
  sample.mesh_id = 4000000000u;
  writer.write(0, sample);
  writer.write_albedo_coverage(0, {0.1, 0.2, 0.3, 0.5});
  EXPECT_EQ(passes.find(PassKind::instance_id)->ids[0], 7u);
  EXPECT_EQ(passes.find(PassKind::material_id)->ids[0], 3u);
  EXPECT_EQ(passes.find(PassKind::mesh_id)->ids[0], 4000000000u) << "all 32 bits";
  EXPECT_EQ(passes.find(PassKind::uv)->values[1], 0.75f);
  EXPECT_EQ(passes.find(PassKind::albedo)->values[2], 0.3f);
  EXPECT_EQ(passes.find(PassKind::coverage)->values[0], 0.5f);
  sample.covered = false;  // over the values just written, as a reused buffer holds the last frame's
  writer.write(0, sample);
  EXPECT_EQ(passes.find(PassKind::instance_id)->ids[0], 0u) << "the background";
  EXPECT_EQ(passes.find(PassKind::mesh_id)->ids[0], 0u);
  EXPECT_EQ(passes.find(PassKind::uv)->values[1], 0.0f);
  EXPECT_EQ(passes.find(PassKind::albedo)->values[2], 0.3f) << "the albedo is written apart";
  FramePasses colour_only(1, 1, std::vector<PassKind>{PassKind::albedo}, infinity);
  EXPECT_FALSE(PassWriter(colour_only, glm::dmat4(1.0), 1.0, NormalSpace::world, infinity).wants_samples());
}

TEST(PassWriter, InstanceIdsAreIndicesPlusOne) {
  Scene scene;
  scene.meshes.resize(3);
  scene.materials.resize(2);
  Instance instance;
  instance.mesh = 2;
  instance.material = 1;
  scene.instances = {Instance{}, instance};
  const InstanceIds ids = instance_ids(scene, 1);
  EXPECT_EQ(ids.instance, 2u);
  EXPECT_EQ(ids.material, 2u);
  EXPECT_EQ(ids.mesh, 3u);
}

}  // namespace
}  // namespace glint
