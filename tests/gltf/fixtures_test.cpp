// The generated glTF fixtures (tests/gltf/fixtures/, written at build time into
// GLINT_GLTF_FIXTURES_DIR): each is loaded and rendered through the library as `glint render FILE --msaa 1`
// would, and its image checked against the property in NAME.expect.json, which the generator derived from
// the geometry, camera and materials it placed (the format is described at the top of
// tests/gltf/fixtures/fixture_builder.h).
// One test per fixture; a failure writes the actual image and the expectation (magenta: not checked) to
// GLINT_BINARY_DIR/tests/gltf-fixtures-out/ and names the worst pixels.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "renderer/image/color.h"
#include "renderer/image/image_io.h"
#include "tests/gltf/assets_support.h"

namespace glint {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// What renderer/gl draws. A fixture, or a shape in one, whose expectation needs a feature that is false
// here is skipped with "needs renderer support for ..." (the rest of the fixture is still checked). All are
// true since the renderer drew the glTF-era Scene fields (commit 93879e7); before it, each of these checks
// failed (run with GLINT_FIXTURES_CHECK_ALL=1 on that tree). A feature the renderer drops or has yet to
// gain gets its constant here, false, rather than a failing main.
constexpr bool renderer_supports_gltf_image_orientation = true;  // Texture::uv_origin_bottom_left == false
constexpr bool renderer_supports_embedded_images = true;         // Texture::encoded (data: URI, bufferView)
constexpr bool renderer_supports_samplers = true;                // Texture::sampler (wrap modes, filters)
constexpr bool renderer_supports_vertex_colors = true;           // Mesh::has_vertex_colors (COLOR_0)
constexpr bool renderer_supports_alpha_modes = true;             // Material::alpha_mode MASK and BLEND
constexpr bool renderer_supports_back_face_culling = true;       // Material::double_sided == false
constexpr bool renderer_supports_back_face_normal_flip = true;   // Material::flip_back_face_normals
constexpr bool renderer_supports_emissive_texture = true;        // Material::emissive_texture
constexpr bool renderer_supports_texture_transform = true;       // KHR_texture_transform's uv_transform
constexpr bool renderer_supports_second_uv_set = true;           // TEXCOORD_1 (TextureBinding::uv_set 1)

// GLINT_FIXTURES_CHECK_ALL=1 checks everything regardless, to see what a renderer change makes pass.
bool check_all() {
  const char* value = std::getenv("GLINT_FIXTURES_CHECK_ALL");
  return value && std::string(value) == "1";
}

std::optional<bool> renderer_supports(const std::string& feature) {
  static const std::map<std::string, bool> features = {
      {"gltf_image_orientation", renderer_supports_gltf_image_orientation},
      {"embedded_images", renderer_supports_embedded_images},
      {"samplers", renderer_supports_samplers},
      {"vertex_colors", renderer_supports_vertex_colors},
      {"alpha_modes", renderer_supports_alpha_modes},
      {"back_face_culling", renderer_supports_back_face_culling},
      {"back_face_normal_flip", renderer_supports_back_face_normal_flip},
      {"emissive_texture", renderer_supports_emissive_texture},
      {"texture_transform", renderer_supports_texture_transform},
      {"second_uv_set", renderer_supports_second_uv_set},
  };
  const auto found = features.find(feature);
  if (found == features.end()) return std::nullopt;
  return found->second || check_all();
}

// A pixel matches when each channel is within 2 levels of the expected sRGB value (continuous, before
// quantisation), or within 1/255 in linear light: near black sRGB levels are finer than the GPU's 8-bit
// texture filtering weights, so a bilinear sample there may be a few levels off while exact in linear terms.
constexpr double tolerance_srgb_levels = 2.0;
constexpr double tolerance_linear = 1.0 / 255.0;

// The build tree's generated folder; GLINT_GLTF_FIXTURES_DIR in the environment points elsewhere (a
// hand-mutated copy, to see a check fail).
fs::path fixtures_dir() {
  if (const char* configured = std::getenv("GLINT_GLTF_FIXTURES_DIR")) return configured;
  return GLINT_GLTF_FIXTURES_DIR;
}

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  return json::parse(in);
}

struct FixtureCase {
  std::string name;
  fs::path file;
  fs::path expect;
};

void PrintTo(const FixtureCase& fixture, std::ostream* out) {
  *out << fixture.file.filename().string();
}

std::vector<FixtureCase> fixture_cases() {
  std::vector<FixtureCase> cases;
  const fs::path index = fixtures_dir() / "index.json";
  if (!fs::exists(index)) return cases;
  const json listed = read_json(index);
  for (const auto& entry : listed["fixtures"]) {
    cases.push_back({entry["name"].get<std::string>(), fixtures_dir() / entry["file"].get<std::string>(),
                     fixtures_dir() / entry["expect"].get<std::string>()});
  }
  return cases;
}

// ---------------------------------------------------------------------------------------------------------
// The checker: which pixels each shape claims, and with what colour

glm::dvec2 point_of(const json& p) {
  return {p[0].get<double>(), p[1].get<double>()};
}
glm::dvec3 color_of(const json& c) {
  return {c[0].get<double>(), c[1].get<double>(), c[2].get<double>()};
}

std::vector<glm::dvec2> points_of(const json& list) {
  std::vector<glm::dvec2> points;
  for (const auto& p : list) points.push_back(point_of(p));
  return points;
}

double distance_to_segment(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double t = glm::dot(ab, ab) > 0 ? std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

bool inside_polygon(glm::dvec2 p, const std::vector<glm::dvec2>& polygon) {  // even-odd rule
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const glm::dvec2 a = polygon[i], b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

double distance_to_edges(glm::dvec2 p, const std::vector<std::pair<glm::dvec2, glm::dvec2>>& edges) {
  double nearest = INFINITY;
  for (const auto& [a, b] : edges) nearest = std::min(nearest, distance_to_segment(p, a, b));
  return nearest;
}

std::vector<std::pair<glm::dvec2, glm::dvec2>> polygon_edges(const std::vector<glm::dvec2>& polygon) {
  std::vector<std::pair<glm::dvec2, glm::dvec2>> edges;
  for (std::size_t i = 0; i < polygon.size(); ++i) edges.emplace_back(polygon[i], polygon[(i + 1) % polygon.size()]);
  return edges;
}

// The outline of a union of triangles that share edges: the edges only one triangle has.
std::vector<std::pair<glm::dvec2, glm::dvec2>> union_outline(const std::vector<std::vector<glm::dvec2>>& triangles) {
  const auto key = [](glm::dvec2 a, glm::dvec2 b) {
    auto k = [](glm::dvec2 p) { return std::make_pair(std::llround(p.x * 1e6), std::llround(p.y * 1e6)); };
    // By value: std::minmax would return references to the two temporaries.
    const auto ka = k(a), kb = k(b);
    return ka < kb ? std::make_pair(ka, kb) : std::make_pair(kb, ka);
  };
  std::map<decltype(key({}, {})), int> count;
  for (const auto& t : triangles) {
    for (const auto& [a, b] : polygon_edges(t)) ++count[key(a, b)];
  }
  std::vector<std::pair<glm::dvec2, glm::dvec2>> outline;
  for (const auto& t : triangles) {
    for (const auto& [a, b] : polygon_edges(t)) {
      if (count[key(a, b)] == 1) outline.emplace_back(a, b);
    }
  }
  return outline;
}

enum class Claim { background, shape, unchecked };

struct Expected {
  int width = 0, height = 0;
  std::vector<Claim> claim;
  std::vector<glm::dvec3> color;
  std::vector<int> owner;             // the shape that claimed the pixel, -1 for the background
  std::vector<std::string> labels;    // per shape
  std::set<std::string> unsupported;  // features the skipped shapes need
  std::vector<std::string> skipped;   // labels of the shapes skipped for them
  std::vector<std::string> problems;  // in the expectation itself
};

Expected expected_image(const json& render, const json& expect) {
  Expected e;
  e.width = render["width"].get<int>();
  e.height = render["height"].get<int>();
  const std::size_t n = static_cast<std::size_t>(e.width) * static_cast<std::size_t>(e.height);
  e.claim.assign(n, Claim::background);
  e.color.assign(n, color_of(render["background"]));
  e.owner.assign(n, -1);
  const double margin = expect.value("edge_margin_px", 1.0);
  const auto at = [&](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(e.width) + static_cast<std::size_t>(x);
  };
  const auto for_pixels = [&](const auto& visit) {
    for (int y = 0; y < e.height; ++y) {
      for (int x = 0; x < e.width; ++x) visit(x, y, glm::dvec2(x + 0.5, y + 0.5), at(x, y));
    }
  };
  const auto exclude = [&](std::size_t i) {
    e.claim[i] = Claim::unchecked;
    e.owner[i] = -1;
  };
  const auto set = [&](std::size_t i, glm::dvec3 color, int shape) {
    e.claim[i] = Claim::shape;
    e.color[i] = color;
    e.owner[i] = shape;
  };
  int index = 0;
  for (const auto& shape : render["shapes"]) {
    const int s = index++;
    e.labels.push_back(shape.value("label", fmt::format("shape {}", s)));
    bool supported = true;
    for (const auto& need : shape.value("needs", json::array())) {
      const std::string feature = need.get<std::string>();
      const auto known = renderer_supports(feature);
      if (!known)
        e.problems.push_back(fmt::format("shape '{}' needs an unknown feature '{}'", e.labels.back(), feature));
      if (!known.value_or(false)) {
        supported = false;
        e.unsupported.insert(feature);
      }
    }
    if (!supported) e.skipped.push_back(e.labels.back());
    const std::string kind = shape["kind"].get<std::string>();
    if (kind == "polygon" || kind == "triangles") {
      std::vector<std::vector<glm::dvec2>> pieces;
      if (kind == "polygon") {
        pieces.push_back(points_of(shape["points"]));
      } else {
        for (const auto& t : shape["triangles"]) pieces.push_back(points_of(t));
      }
      const auto outline = kind == "polygon" ? polygon_edges(pieces.front()) : union_outline(pieces);
      const glm::dvec3 color = color_of(shape["color"]);
      for_pixels([&](int, int, glm::dvec2 c, std::size_t i) {
        const bool inside =
            std::any_of(pieces.begin(), pieces.end(), [&](const auto& p) { return inside_polygon(c, p); });
        const bool near = distance_to_edges(c, outline) < margin;
        if (!supported ? inside || near : near) {
          exclude(i);
        } else if (inside) {
          set(i, color, s);
        }
      });
    } else if (kind == "pixels") {
      const auto region = points_of(shape["region"]);
      const auto edges = polygon_edges(region);
      for_pixels([&](int, int, glm::dvec2 c, std::size_t i) {
        if (inside_polygon(c, region) || distance_to_edges(c, edges) < margin) exclude(i);
      });
      if (supported) {
        for (const auto& p : shape["pixels"]) {
          const int x = p[0].get<int>(), y = p[1].get<int>();
          set(at(x, y), {p[2].get<double>(), p[3].get<double>(), p[4].get<double>()}, s);
        }
      }
    } else if (kind == "point") {
      const glm::dvec2 p = point_of(shape["at"]);
      const int px = static_cast<int>(std::floor(p.x)), py = static_cast<int>(std::floor(p.y));
      for (int y = py - 1; y <= py + 1; ++y) {
        for (int x = px - 1; x <= px + 1; ++x) {
          if (x >= 0 && y >= 0 && x < e.width && y < e.height) exclude(at(x, y));
        }
      }
      if (supported && px >= 0 && py >= 0 && px < e.width && py < e.height)
        set(at(px, py), color_of(shape["color"]), s);
    } else if (kind == "segment") {
      const glm::dvec2 a = point_of(shape["from"]), b = point_of(shape["to"]);
      const glm::dvec3 color = color_of(shape["color"]);
      for_pixels([&](int, int, glm::dvec2 c, std::size_t i) {
        const double d = distance_to_segment(c, a, b);
        if (d >= 1.5) return;
        const bool on_line = d < 0.1 && glm::length(c - a) >= 1.0 && glm::length(c - b) >= 1.0;
        if (supported && on_line) {
          set(i, color, s);
        } else if (e.owner[i] != s) {
          exclude(i);
        }
      });
    } else {
      e.problems.push_back(fmt::format("unknown shape kind '{}'", kind));
    }
  }
  return e;
}

struct Verdict {
  long checked = 0, mismatched = 0;
  std::vector<long> checked_per_shape, mismatched_per_shape;
  long background_checked = 0, background_mismatched = 0;
  std::vector<std::string> worst;  // a few mismatching pixels, described
};

double level_difference(double actual, double expected) {
  if (std::abs(actual - expected) <= tolerance_linear) return 0.0;
  return std::abs(srgb_encode(actual) - srgb_encode(expected)) * 255.0;
}

glm::ivec3 srgb8(glm::dvec3 linear) {
  return {static_cast<int>(std::lround(srgb_encode(linear.x) * 255)),
          static_cast<int>(std::lround(srgb_encode(linear.y) * 255)),
          static_cast<int>(std::lround(srgb_encode(linear.z) * 255))};
}

Verdict judge(const Expected& e, const Image& image) {
  Verdict v;
  v.checked_per_shape.assign(e.labels.size(), 0);
  v.mismatched_per_shape.assign(e.labels.size(), 0);
  for (int y = 0; y < e.height; ++y) {
    for (int x = 0; x < e.width; ++x) {
      const std::size_t i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(e.width) + static_cast<std::size_t>(x);
      if (e.claim[i] == Claim::unchecked) continue;
      const float* p = image.pixel(x, y);
      const glm::dvec3 actual(p[0], p[1], p[2]);
      double worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, level_difference(actual[c], e.color[i][c]));
      const bool bad = worst > tolerance_srgb_levels;
      ++v.checked;
      v.mismatched += bad;
      if (e.owner[i] >= 0) {
        ++v.checked_per_shape[static_cast<std::size_t>(e.owner[i])];
        v.mismatched_per_shape[static_cast<std::size_t>(e.owner[i])] += bad;
      } else {
        ++v.background_checked;
        v.background_mismatched += bad;
      }
      if (bad && v.worst.size() < 8) {
        const glm::ivec3 want = srgb8(e.color[i]), got = srgb8(actual);
        v.worst.push_back(fmt::format(
            "({}, {}) in {}: expected sRGB ({}, {}, {}), got ({}, {}, {})", x, y,
            e.owner[i] >= 0 ? "'" + e.labels[static_cast<std::size_t>(e.owner[i])] + "'" : std::string("background"),
            want.x, want.y, want.z, got.x, got.y, got.z));
      }
    }
  }
  return v;
}

Image expectation_picture(const Expected& e) {
  Image picture(e.width, e.height);
  for (int y = 0; y < e.height; ++y) {
    for (int x = 0; x < e.width; ++x) {
      const std::size_t i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(e.width) + static_cast<std::size_t>(x);
      const glm::dvec3 c = e.claim[i] == Claim::unchecked ? glm::dvec3(1, 0, 1) : e.color[i];
      float* p = picture.pixel(x, y);
      p[0] = static_cast<float>(std::clamp(c.x, 0.0, 1.0));
      p[1] = static_cast<float>(std::clamp(c.y, 0.0, 1.0));
      p[2] = static_cast<float>(std::clamp(c.z, 0.0, 1.0));
      p[3] = 1.0f;
    }
  }
  return picture;
}

LoadOptions load_options(const json& options) {
  LoadOptions load;
  if (options.contains("scene")) load.scene_index = options["scene"].get<int>();
  if (options.contains("camera")) load.camera = options["camera"].get<std::string>();
  if (options.contains("time")) load.time = options["time"].get<double>();
  if (options.contains("animation")) load.animation = options["animation"].get<std::string>();
  return load;
}

std::string joined(const std::set<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// ---------------------------------------------------------------------------------------------------------

class GeneratedFixture : public testing::TestWithParam<FixtureCase> {};

TEST_P(GeneratedFixture, RendersThePropertyItsGeometryImplies) {
  const FixtureCase& fixture = GetParam();
  const json expect = read_json(fixture.expect);
  SCOPED_TRACE(fmt::format("{}: {}", fixture.file.filename().string(), expect["description"].get<std::string>()));
  std::set<std::string> missing;
  for (const auto& need : expect.value("needs", json::array())) {
    const auto known = renderer_supports(need.get<std::string>());
    ASSERT_TRUE(known.has_value()) << "unknown feature " << need;
    if (!*known) missing.insert(need.get<std::string>());
  }
  if (!missing.empty()) GTEST_SKIP() << "needs renderer support for " << joined(missing);

  std::set<std::string> unsupported;
  std::vector<std::string> skipped;
  long checked_shapes = 0;
  for (const auto& render : expect["renders"]) {
    const std::string label = render["label"].get<std::string>();
    SCOPED_TRACE("render: " + label);
    const Expected expected = expected_image(render, expect);
    for (const auto& problem : expected.problems) ADD_FAILURE() << "the expectation is broken: " << problem;
    unsupported.insert(expected.unsupported.begin(), expected.unsupported.end());
    skipped.insert(skipped.end(), expected.skipped.begin(), expected.skipped.end());

    const Scene scene = load_scene(fixture.file, load_options(render["options"]));
    RenderSettings settings;
    settings.frame.width = expected.width;
    settings.frame.height = expected.height;
    settings.frame.msaa = 1;
    const glm::dvec3 background = color_of(render["background"]);
    settings.frame.background = glm::dvec4(background, 1.0);
    const Image image = shared_renderer().render(scene, settings);
    ASSERT_EQ(image.width, expected.width);
    ASSERT_EQ(image.height, expected.height);

    const Verdict verdict = judge(expected, image);
    bool ok = verdict.mismatched == 0;
    EXPECT_EQ(verdict.mismatched, 0) << verdict.mismatched << " of " << verdict.checked
                                     << " checked pixels differ, e.g.\n  "
                                     << fmt::format("{}", fmt::join(verdict.worst, "\n  "));
    for (std::size_t s = 0; s < expected.labels.size(); ++s) {
      const bool was_skipped =
          std::find(expected.skipped.begin(), expected.skipped.end(), expected.labels[s]) != expected.skipped.end();
      if (was_skipped) continue;
      ++checked_shapes;
      // A shape with no checked pixel would pass vacuously: that is a broken expectation, not a pass.
      EXPECT_GT(verdict.checked_per_shape[s], 0) << "shape '" << expected.labels[s] << "' has no checked pixel";
      ok &= verdict.checked_per_shape[s] > 0;
      EXPECT_EQ(verdict.mismatched_per_shape[s], 0)
          << "shape '" << expected.labels[s] << "': " << verdict.mismatched_per_shape[s] << " of "
          << verdict.checked_per_shape[s] << " pixels differ";
    }
    EXPECT_GT(verdict.background_checked, 0) << "no background pixel checked";
    EXPECT_EQ(verdict.background_mismatched, 0)
        << verdict.background_mismatched << " of " << verdict.background_checked << " background pixels are drawn on";
    if (!ok) {
      const fs::path out = fs::path(GLINT_BINARY_DIR) / "tests" / "gltf-fixtures-out";
      fs::create_directories(out);
      std::string stem = fmt::format("{}-{}", fixture.name, label);
      std::replace_if(
          stem.begin(), stem.end(),
          [](char c) { return !std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_'; }, '_');
      write_image(image, out / (stem + ".actual.png"), ImageFormat::png, EncodeOptions{});
      write_image(expectation_picture(expected), out / (stem + ".expected.png"), ImageFormat::png, EncodeOptions{});
      ADD_FAILURE() << "wrote " << (out / (stem + ".actual.png")).string() << " and "
                    << (out / (stem + ".expected.png")).string() << " (magenta: not checked)";
    }
  }
  if (!unsupported.empty()) {
    GTEST_SKIP() << "needs renderer support for " << joined(unsupported) << ": " << skipped.size()
                 << " shape(s) not checked (" << fmt::format("{}", fmt::join(skipped, "; ")) << "); the other "
                 << checked_shapes << " shape(s) were checked";
  }
}

// The checker itself, without GL (one test for all fixtures: a process per fixture costs more than the
// check): for every render, the expected picture passes, and a picture of the background alone fails every
// shape drawn in a colour other than the background's.
void check_expectation_against_itself(const FixtureCase& fixture) {
  const json expect = read_json(fixture.expect);
  for (const auto& render : expect["renders"]) {
    SCOPED_TRACE(fmt::format("{}, render {}", fixture.file.filename().string(), render["label"].get<std::string>()));
    const Expected expected = expected_image(render, expect);
    EXPECT_TRUE(expected.problems.empty());
    EXPECT_EQ(judge(expected, expectation_picture(expected)).mismatched, 0);
    Image blank(expected.width, expected.height);
    const glm::dvec3 background = color_of(render["background"]);
    for (int y = 0; y < blank.height; ++y) {
      for (int x = 0; x < blank.width; ++x) {
        float* p = blank.pixel(x, y);
        p[0] = static_cast<float>(background.x);
        p[1] = static_cast<float>(background.y);
        p[2] = static_cast<float>(background.z);
        p[3] = 1.0f;
      }
    }
    const Verdict verdict = judge(expected, blank);
    for (std::size_t s = 0; s < expected.labels.size(); ++s) {
      const json& shape = render["shapes"][s];
      if (shape.contains("color") && glm::length(color_of(shape["color"]) - background) < 1e-9)
        continue;                                       // drawn as background
      if (verdict.checked_per_shape[s] == 0) continue;  // skipped shape
      EXPECT_GT(verdict.mismatched_per_shape[s], 0) << "shape '" << expected.labels[s] << "' passes on a blank image";
    }
  }
}

TEST(GeneratedFixtures, EveryExpectationAcceptsItselfAndRejectsABlankImage) {
  for (const FixtureCase& fixture : fixture_cases()) check_expectation_against_itself(fixture);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, GeneratedFixture, testing::ValuesIn(fixture_cases()),
                         [](const testing::TestParamInfo<FixtureCase>& param) { return param.param.name; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(GeneratedFixture);

TEST(GeneratedFixtures, TheGeneratorWroteEveryFixture) {
  const auto cases = fixture_cases();
  ASSERT_FALSE(cases.empty()) << "no index.json in " << fixtures_dir() << " (the glint_gltf_fixtures target writes it)";
  EXPECT_GE(cases.size(), 28u);
  for (const auto& c : cases) {
    EXPECT_TRUE(fs::is_regular_file(c.file)) << c.file;
    EXPECT_TRUE(fs::is_regular_file(c.expect)) << c.expect;
  }
}

}  // namespace
}  // namespace glint
