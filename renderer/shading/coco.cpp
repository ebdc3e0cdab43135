#include "renderer/shading/coco.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <map>
#include <utility>

#include "renderer/base/errors.h"

namespace glint {

std::vector<std::uint32_t> mask_run_lengths(const std::vector<bool>& column_major) {
  std::vector<std::uint32_t> counts;
  bool value = false;
  std::uint32_t run = 0;
  for (const bool pixel : column_major) {
    if (pixel != value) {
      counts.push_back(run);
      run = 0;
      value = pixel;
    }
    ++run;
  }
  counts.push_back(run);
  return counts;
}

std::string compressed_rle(const std::vector<std::uint32_t>& counts) {
  // Each count (after the first two, as the difference from the count two before) in 5-bit groups, least significant
  // first, each group + 48 as a character, bit 5 set while more groups follow: pycocotools' rleToString.
  std::string out;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    long long x = counts[i];
    if (i > 2) x -= static_cast<long long>(counts[i - 2]);
    bool more = true;
    while (more) {
      long long c = x & 0x1f;
      x >>= 5;  // arithmetic: a negative difference keeps its sign
      more = (c & 0x10) != 0 ? x != -1 : x != 0;
      if (more) c |= 0x20;
      out += static_cast<char>(c + 48);
    }
  }
  return out;
}

const char* to_string(CocoCategories categories) {
  return categories == CocoCategories::node ? "node" : "material";
}

namespace {

std::string category_of(const Scene& scene, std::size_t instance, CocoCategories categories) {
  const Instance& placed = scene.instances.at(instance);
  if (categories == CocoCategories::node)
    return placed.name.empty() ? fmt::format("instance {}", instance) : placed.name;
  const Material& material = scene.materials.at(placed.material);
  return material.name.empty() ? fmt::format("material {}", placed.material) : material.name;
}

}  // namespace

CocoImage coco_image(const Scene& scene, const FramePasses& passes, std::size_t order, std::string file_name,
                     CocoCategories categories) {
  const PassLayer* ids = passes.find(PassKind::instance_id);
  GLINT_CHECK(ids != nullptr);
  CocoImage image;
  image.order = order;
  image.file_name = std::move(file_name);
  image.width = passes.width;
  image.height = passes.height;
  // Which instances the frame shows, then one column-major mask each.
  std::map<std::uint32_t, CocoAnnotation> seen;
  const auto w = static_cast<std::size_t>(passes.width), h = static_cast<std::size_t>(passes.height);
  for (std::size_t y = 0; y < h; ++y) {
    for (std::size_t x = 0; x < w; ++x) {
      const std::uint32_t id = ids->ids[y * w + x];
      if (id == 0 || id > scene.instances.size()) continue;
      auto [at, added] = seen.try_emplace(id);
      CocoAnnotation& annotation = at->second;
      if (added) {
        annotation.instance_id = id;
        annotation.category = category_of(scene, id - 1, categories);
        annotation.supercategory = to_string(categories);
        annotation.box = {static_cast<int>(x), static_cast<int>(y), static_cast<int>(x), static_cast<int>(y)};
      }
      ++annotation.area;
      annotation.box = {
          std::min(annotation.box[0], static_cast<int>(x)), std::min(annotation.box[1], static_cast<int>(y)),
          std::max(annotation.box[2], static_cast<int>(x)), std::max(annotation.box[3], static_cast<int>(y))};
    }
  }
  std::vector<bool> mask(w * h);
  for (auto& [id, annotation] : seen) {
    for (std::size_t x = 0; x < w; ++x)
      for (std::size_t y = 0; y < h; ++y) mask[x * h + y] = ids->ids[y * w + x] == id;
    annotation.rle = compressed_rle(mask_run_lengths(mask));
    // From the corners to COCO's [x, y, width, height].
    annotation.box = {annotation.box[0], annotation.box[1], annotation.box[2] - annotation.box[0] + 1,
                      annotation.box[3] - annotation.box[1] + 1};
    image.annotations.push_back(std::move(annotation));
  }
  return image;
}

nlohmann::json coco_document(std::vector<CocoImage> images) {
  std::stable_sort(images.begin(), images.end(),
                   [](const CocoImage& a, const CocoImage& b) { return a.order < b.order; });
  nlohmann::json image_entries = nlohmann::json::array(), annotations = nlohmann::json::array(),
                 categories = nlohmann::json::array();
  std::map<std::string, std::size_t> category_ids;
  std::size_t annotation_id = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const CocoImage& image = images[i];
    const std::size_t image_id = i + 1;
    image_entries.push_back({{"id", image_id},
                             {"file_name", image.file_name},
                             {"width", image.width},
                             {"height", image.height},
                             {"glint_order", image.order}});
    for (const CocoAnnotation& annotation : image.annotations) {
      auto [at, added] = category_ids.try_emplace(annotation.category, category_ids.size() + 1);
      if (added)
        categories.push_back(
            {{"id", at->second}, {"name", annotation.category}, {"supercategory", annotation.supercategory}});
      annotations.push_back({{"id", ++annotation_id},
                             {"image_id", image_id},
                             {"category_id", at->second},
                             {"segmentation", {{"size", {image.height, image.width}}, {"counts", annotation.rle}}},
                             {"area", annotation.area},
                             {"bbox", {annotation.box[0], annotation.box[1], annotation.box[2], annotation.box[3]}},
                             {"iscrowd", 0},
                             {"glint_instance_id", annotation.instance_id}});
    }
  }
  return {{"info", {{"description", "instance annotations from glint's ID pass (docs/passes.md)"}}},
          {"images", image_entries},
          {"annotations", annotations},
          {"categories", categories}};
}

std::vector<CocoImage> coco_images(const nlohmann::json& document, const std::string& file) {
  const auto fail = [&file](const std::string& pointer, const std::string& message) {
    throw InputError(file, pointer, message + " (not a COCO file glint wrote)");
  };
  if (!document.is_object()) fail("", "expected an object");
  for (const char* key : {"images", "annotations", "categories"}) {
    if (!document.contains(key) || !document[key].is_array()) fail(fmt::format("/{}", key), "expected an array");
  }
  std::map<std::size_t, std::pair<std::string, std::string>> category_names;  // id -> name, supercategory
  std::map<std::size_t, std::size_t> image_index;                             // COCO id -> index into `images`
  std::vector<CocoImage> images;
  try {
    for (const nlohmann::json& category : document["categories"])
      category_names[category.at("id").get<std::size_t>()] = {category.at("name").get<std::string>(),
                                                              category.at("supercategory").get<std::string>()};
    for (const nlohmann::json& entry : document["images"]) {
      CocoImage image;
      image.order = entry.at("glint_order").get<std::size_t>();
      image.file_name = entry.at("file_name").get<std::string>();
      image.width = entry.at("width").get<int>();
      image.height = entry.at("height").get<int>();
      image_index[entry.at("id").get<std::size_t>()] = images.size();
      images.push_back(std::move(image));
    }
    for (std::size_t i = 0; i < document["annotations"].size(); ++i) {
      const nlohmann::json& entry = document["annotations"][i];
      const auto image = image_index.find(entry.at("image_id").get<std::size_t>());
      const auto category = category_names.find(entry.at("category_id").get<std::size_t>());
      if (image == image_index.end() || category == category_names.end())
        fail(fmt::format("/annotations/{}", i), "names an image or category the file does not have");
      CocoAnnotation annotation;
      annotation.category = category->second.first;
      annotation.supercategory = category->second.second;
      annotation.instance_id = entry.at("glint_instance_id").get<std::uint32_t>();
      annotation.rle = entry.at("segmentation").at("counts").get<std::string>();
      annotation.area = entry.at("area").get<std::size_t>();
      const nlohmann::json& box = entry.at("bbox");
      for (std::size_t c = 0; c < 4; ++c) annotation.box[c] = box.at(c).get<int>();
      images[image->second].annotations.push_back(std::move(annotation));
    }
  } catch (const nlohmann::json::exception& error) {
    fail("", error.what());
  }
  return images;
}

}  // namespace glint
