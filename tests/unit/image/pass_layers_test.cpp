// The passes' layers: channel names as OpenEXR, Nuke and Blender name them, one per component, and each layer
// starting as its background.
#include "renderer/image/pass_layers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace glint {
namespace {

TEST(PassLayers, ChannelNamesFollowTheExrConventions) {
  EXPECT_EQ(pass_channels(PassKind::depth).front(), "Z");
  EXPECT_EQ(
      std::vector<std::string_view>(pass_channels(PassKind::normal).begin(), pass_channels(PassKind::normal).end()),
      (std::vector<std::string_view>{"N.X", "N.Y", "N.Z"}));
  EXPECT_EQ(pass_channels(PassKind::position)[2], "P.Z");
  EXPECT_EQ(pass_channels(PassKind::albedo)[0], "albedo.R");
  EXPECT_EQ(pass_channels(PassKind::uv).size(), 2u);
  // Every channel of every pass distinct, and none the colour's.
  std::set<std::string_view> seen{"R", "G", "B", "A"};
  for (int i = 0; i <= static_cast<int>(PassKind::coverage); ++i) {
    for (const std::string_view channel : pass_channels(static_cast<PassKind>(i)))
      EXPECT_TRUE(seen.insert(channel).second) << channel;
  }
  EXPECT_TRUE(is_integer_pass(PassKind::instance_id));
  EXPECT_TRUE(is_integer_pass(PassKind::mesh_id));
  EXPECT_FALSE(is_integer_pass(PassKind::depth));
}

TEST(PassLayers, EachLayerStartsAsItsBackground) {
  const std::vector<PassKind> passes{PassKind::depth, PassKind::normal, PassKind::material_id, PassKind::distance};
  const FramePasses frame(3, 2, passes, std::numeric_limits<double>::infinity());
  ASSERT_EQ(frame.layers.size(), passes.size());
  EXPECT_EQ(frame.pixel_count(), 6u);
  EXPECT_EQ(frame.find(PassKind::depth)->values.size(), 6u);
  EXPECT_TRUE(std::isinf(frame.find(PassKind::depth)->values[5]));
  EXPECT_TRUE(std::isinf(frame.find(PassKind::distance)->values[0]));
  EXPECT_EQ(frame.find(PassKind::normal)->values.size(), 18u);
  EXPECT_EQ(frame.find(PassKind::normal)->values[4], 0.0f);
  EXPECT_EQ(frame.find(PassKind::material_id)->ids, std::vector<std::uint32_t>(6, 0u));
  EXPECT_TRUE(frame.find(PassKind::material_id)->values.empty());
  EXPECT_EQ(frame.find(PassKind::uv), nullptr);
  EXPECT_EQ(FramePasses(2, 2, passes, -1.0).find(PassKind::depth)->values[0], -1.0f);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(PassLayers, ReuseForKeepsTheBuffersOfTheSamePasses) {
  FramePasses frame(4, 4, std::vector<PassKind>{PassKind::depth, PassKind::instance_id}, 0.0);
  frame.find(PassKind::depth)->values[3] = 7.0f;
  frame.find(PassKind::instance_id)->ids[2] = 9u;
  const float* depth_buffer = frame.find(PassKind::depth)->values.data();
  frame.reuse_for(4, 4, std::vector<PassKind>{PassKind::normal, PassKind::depth});
  ASSERT_EQ(frame.layers.size(), 2u);
  EXPECT_EQ(frame.layers[0].pass, PassKind::normal) << "in the order asked for";
  EXPECT_EQ(frame.find(PassKind::depth)->values.data(), depth_buffer) << "the same buffer";
  EXPECT_EQ(frame.find(PassKind::depth)->values[3], 7.0f) << "as it was: the writer writes every pixel";
  EXPECT_EQ(frame.find(PassKind::instance_id), nullptr);
  EXPECT_EQ(frame.find(PassKind::normal)->values.size(), 48u);
}

}  // namespace
}  // namespace glint
