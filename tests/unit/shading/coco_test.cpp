// COCO annotations: masks in COCO's compressed RLE (checked against counts worked out by hand from pycocotools'
// rleToString, and decoded back by an independent decoder written from the format), boxes and areas from the ID pass,
// and numbering that survives a merge.
#include "renderer/shading/coco.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "renderer/base/errors.h"

namespace glint {
namespace {

// COCO's compressed counts back to counts (pycocotools' rleFrString), written from the format, not from the encoder.
std::vector<std::uint32_t> decoded_counts(const std::string& text) {
  std::vector<std::uint32_t> counts;
  std::size_t p = 0;
  while (p < text.size()) {
    long long x = 0;
    int k = 0;
    bool more = true;
    while (more) {
      const long long c = static_cast<long long>(text[p]) - 48;
      x |= (c & 0x1f) << (5 * k);
      more = (c & 0x20) != 0;
      ++p;
      ++k;
      if (!more && (c & 0x10) != 0) x |= -1LL << (5 * k);
    }
    if (counts.size() > 2) x += counts[counts.size() - 2];
    counts.push_back(static_cast<std::uint32_t>(x));
  }
  return counts;
}

TEST(Coco, CompressedRleMatchesCountsWorkedOutByHand) {
  EXPECT_EQ(compressed_rle({3, 2, 1}), "321");
  // 40 = 8 + 32 * 1: 'X' (8 | 0x20, + 48) then '1'; 100 = 4 + 32 * 3: 'T' then '3'; the fourth count as 7 - 5 = 2.
  EXPECT_EQ(compressed_rle({40, 5, 100, 7}), "X15T32");
  // A count smaller than the one two before: a negative difference.
  EXPECT_EQ(decoded_counts(compressed_rle({10, 20, 30, 1, 2})), (std::vector<std::uint32_t>{10, 20, 30, 1, 2}));
}

TEST(Coco, RunLengthsStartWithZeros) {
  EXPECT_EQ(mask_run_lengths({true, true, false}), (std::vector<std::uint32_t>{0, 2, 1}));
  EXPECT_EQ(mask_run_lengths({false, false}), (std::vector<std::uint32_t>{2}));
}

TEST(Coco, RandomMasksDecodeToThemselves) {
  std::mt19937 random(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<bool> mask(static_cast<std::size_t>(random() % 500 + 1));
    for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = random() % 5 == 0 || (i > 0 && mask[i - 1] && random() % 3);
    const std::vector<std::uint32_t> counts = decoded_counts(compressed_rle(mask_run_lengths(mask)));
    std::vector<bool> back;
    bool value = false;
    for (const std::uint32_t count : counts) {
      back.insert(back.end(), count, value);
      value = !value;
    }
    ASSERT_EQ(back, mask) << "trial " << trial;
  }
}

TEST(Coco, AnnotationsComeFromTheIdPassColumnByColumn) {
  Scene scene;
  scene.materials.resize(2);
  scene.materials[0].name = "wood";
  scene.materials[1].name = "metal";
  Instance a, b;
  b.material = 1;
  scene.instances = {a, b};
  FramePasses passes(3, 2, std::vector<PassKind>{PassKind::instance_id}, 0.0);
  // Rows top first:  1 1 0
  //                  2 1 0
  passes.find(PassKind::instance_id)->ids = {1, 1, 0, 2, 1, 0};
  const CocoImage image = coco_image(scene, passes, 4, "a.png");
  ASSERT_EQ(image.annotations.size(), 2u);
  const CocoAnnotation& first = image.annotations[0];
  EXPECT_EQ(first.category, "wood");
  EXPECT_EQ(first.area, 3u);
  EXPECT_EQ(first.box, (std::array<int, 4>{0, 0, 2, 2}));
  // Column by column: (1, 0) (1, 1) (0, 0): 0 zeros, 1 one, 1 zero, 2 ones, 2 zeros.
  EXPECT_EQ(decoded_counts(first.rle), (std::vector<std::uint32_t>{0, 1, 1, 2, 2}));
  EXPECT_EQ(image.annotations[1].category, "metal");
  EXPECT_EQ(image.annotations[1].box, (std::array<int, 4>{0, 1, 1, 1}));
}

TEST(Coco, CategoriesFromNodesNameEachInstanceByItsNode) {
  Scene scene;
  scene.materials.resize(1);
  scene.materials[0].name = "wood";
  Instance a, b;
  a.name = "chair";
  scene.instances = {a, b};  // b: an unnamed node
  FramePasses passes(2, 1, std::vector<PassKind>{PassKind::instance_id}, 0.0);
  passes.find(PassKind::instance_id)->ids = {1, 2};
  const CocoImage image = coco_image(scene, passes, 0, "a.png", CocoCategories::node);
  ASSERT_EQ(image.annotations.size(), 2u);
  EXPECT_EQ(image.annotations[0].category, "chair");
  EXPECT_EQ(image.annotations[1].category, "instance 1") << "an unnamed node, by its instance's index";
  EXPECT_EQ(image.annotations[0].supercategory, "node");
  const nlohmann::json document = coco_document({image});
  EXPECT_EQ(document["categories"][0]["supercategory"], "node");
  EXPECT_EQ(coco_images(document, "coco.json")[0].annotations[1].supercategory, "node") << "kept through a merge";
  EXPECT_EQ(coco_image(scene, passes, 0, "a.png").annotations[1].category, "wood") << "materials by default";
}

TEST(Coco, ImagesAreNumberedInTheirOrderAndSurviveAMerge) {
  CocoImage late, early;
  late.order = 9;
  late.file_name = "late.png";
  late.annotations.push_back({"metal", "material", 2, "321", 6, {1, 2, 3, 2}});
  early.order = 1;
  early.file_name = "early.png";
  early.annotations.push_back({"wood", "material", 1, "X15T32", 4, {0, 0, 2, 2}});
  const nlohmann::json document = coco_document({late, early});
  EXPECT_EQ(document["images"][0]["file_name"], "early.png");
  EXPECT_EQ(document["images"][0]["id"], 1);
  EXPECT_EQ(document["categories"][0]["name"], "wood") << "numbered as they first appear, image by image";
  EXPECT_EQ(document["annotations"][1]["image_id"], 2);
  EXPECT_EQ(document["annotations"][1]["category_id"], 2);
  EXPECT_EQ(document["annotations"][1]["bbox"], nlohmann::json({1, 2, 3, 2}));
  // Read back and written again: the same file, whichever order the images come in.
  std::vector<CocoImage> back = coco_images(document, "coco.json");
  std::reverse(back.begin(), back.end());
  EXPECT_EQ(coco_document(back), document);
  EXPECT_THROW(coco_images(nlohmann::json{{"images", 3}}, "bad.json"), InputError);
}

}  // namespace
}  // namespace glint
