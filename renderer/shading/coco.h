#pragma once
// COCO instance annotations from the instance ID pass (docs/passes.md, "COCO"): one image entry per frame, one
// annotation per instance it shows, with its category (its material's name, or its node's), its mask as COCO's
// compressed RLE (what pycocotools' mask.decode reads), its box and area. A run's frames are gathered in their order
// and numbered once, so that shards merged (glint coco merge) make the very file a single process would have written.
#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "renderer/image/pass_layers.h"
#include "renderer/scene/scene.h"

namespace glint {

// What an annotation's category is named after: the instance's material, or the scene node that places it.
enum class CocoCategories { material, node };
const char* to_string(CocoCategories categories);  // "material", "node": the categories' supercategory

struct CocoAnnotation {
  std::string category;
  std::string supercategory = "material";
  std::uint32_t instance_id = 0;
  std::string rle;  // COCO's compressed counts of the mask, column by column
  std::size_t area = 0;
  std::array<int, 4> box{};  // x, y, width, height in pixels
};

struct CocoImage {
  std::size_t order = 0;  // the job's or view's index: images are numbered in this order
  std::string file_name;
  int width = 0, height = 0;
  std::vector<CocoAnnotation> annotations;  // by instance ID
};

// The frame's annotations from `passes`, which must hold the instance ID pass, in categories named by `categories`
// (an unnamed material or node: "material N", "instance N" by its index).
CocoImage coco_image(const Scene& scene, const FramePasses& passes, std::size_t order, std::string file_name,
                     CocoCategories categories = CocoCategories::material);

// The COCO file of `images`: images numbered from 1 in their order, categories in the order they first appear,
// annotations numbered from 1 image by image.
nlohmann::json coco_document(std::vector<CocoImage> images);

// The images of a file coco_document wrote, for a merge; InputError naming `file` and the JSON path otherwise.
std::vector<CocoImage> coco_images(const nlohmann::json& document, const std::string& file);

// Run lengths of a mask read column by column, starting with a run of zeros (possibly empty), as COCO counts them;
// and those counts as COCO's compressed string (pycocotools' rleToString).
std::vector<std::uint32_t> mask_run_lengths(const std::vector<bool>& column_major);
std::string compressed_rle(const std::vector<std::uint32_t>& counts);

}  // namespace glint
