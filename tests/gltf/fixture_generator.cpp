// Writes glint's generated glTF fixtures (issue 3, point 7) into the folder named on the command line: one
// glTF file per fixture (with the .bin and .png files it keeps outside, where it does), NAME.expect.json
// saying what its image must show, and index.json listing them all. tests/gltf/fixtures_test.cpp renders
// each and checks the expectation; tests/gltf/validate_fixtures.mjs runs the Khronos glTF-Validator over
// every file.
//
// Every expectation is computed here from what this program placed: pixel polygons by projecting the
// vertices through the fixture's own camera, colours from glTF's definitions (sRGB-decoded texels through the
// sampler's filter and wrap, linear vertex colours, normalised integers, the light's cosine and inverse-square
// falloff) under glint's documented Phong mapping (README, "How it renders"): with roughness 1 there is no
// specular, glTF lights carry no ambient term, so a lit pixel is base colour x light x cos, and a material
// whose base colour is black shows its emissive colour exactly. Nothing of glint's library is linked: the
// expectation must not share the code it checks.
//
// Expectation format (read by fixtures_test.cpp): {"file", "description", "needs", "renders": [{"label",
// "options": {scene, camera, time}, "width", "height", "background", "shapes": [...]}]}. Shapes are listed
// back to front; pixel coordinates have (0,0) at the top-left corner of the image and pixel (x, y) covers
// [x, x+1] x [y, y+1]. Kinds:
//   polygon   {points, color}: pixels whose centre lies inside, farther than `margin` from every edge
//   triangles {triangles, color}: the same for a union of triangles (a skinned or morphed mesh)
//   pixels    {region, pixels: [[x, y, r, g, b], ...]}: inside `region`, exactly the pixels listed are checked
//   point     {at, color}: the pixel that contains `at`; its neighbours are not checked
//   segment   {from, to, color}: pixels whose centre lies on the segment, away from its ends
// Every pixel that no shape claims or excludes must be the background. A shape's "needs" names renderer
// features its expectation depends on, for the test to skip what the renderer does not draw yet.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using Bytes = std::vector<std::uint8_t>;

constexpr int gl_byte = 5120, gl_unsigned_byte = 5121, gl_short = 5122, gl_unsigned_short = 5123,
              gl_unsigned_int = 5125, gl_float = 5126;
constexpr int gl_array_buffer = 34962, gl_element_array_buffer = 34963;
constexpr int gl_nearest = 9728, gl_linear = 9729, gl_linear_mipmap_linear = 9987;
constexpr int gl_repeat = 10497, gl_clamp_to_edge = 33071, gl_mirrored_repeat = 33648;
constexpr int mode_points = 0, mode_lines = 1, mode_line_loop = 2, mode_line_strip = 3, mode_triangles = 4,
              mode_triangle_strip = 5, mode_triangle_fan = 6;

// Pixels whose centre is nearer than this to an edge of a shape are not checked: rasterisation decides
// them by rules (top-left, diamond exit) this program does not model.
constexpr double edge_margin_px = 1.0;
// Nearest-filtered texels: a pixel whose texture coordinate lies within this fraction of a texel of a texel
// boundary is not checked (the GPU interpolates coordinates in float).
constexpr double texel_boundary_margin = 0.05;

const glm::dvec3 background_color{0.02, 0.04, 0.08};

// ---------------------------------------------------------------------------------------------------------
// Bytes, PNG, base64

template <class T>
void put(Bytes& out, T value) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  out.insert(out.end(), raw, raw + sizeof(T));
}

void pad_to(Bytes& out, std::size_t alignment, std::uint8_t fill = 0) {
  while (out.size() % alignment != 0) out.push_back(fill);
}

void put_be32(Bytes& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(value >> shift));
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

void png_chunk(Bytes& png, const char* type, const Bytes& data) {
  put_be32(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = png.size();
  png.insert(png.end(), type, type + 4);
  png.insert(png.end(), data.begin(), data.end());
  put_be32(png, crc32(png.data() + start, png.size() - start));
}

// An 8-bit sRGB-encoded RGBA picture (straight alpha), top row first: what a PNG holds.
struct Picture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  const std::uint8_t* at(int x, int y) const {
    return rgba.data() +
           (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  }
};

// PNG with stored (uncompressed) deflate blocks: small pictures, no zlib needed, every byte predictable.
Bytes encode_png(const Picture& picture) {
  Bytes raw;
  for (int y = 0; y < picture.height; ++y) {
    raw.push_back(0);  // filter: none
    raw.insert(raw.end(), picture.at(0, y), picture.at(0, y) + static_cast<std::size_t>(picture.width) * 4);
  }
  Bytes zlib = {0x78, 0x01};
  std::uint32_t a = 1, b = 0;
  for (std::uint8_t byte : raw) {
    a = (a + byte) % 65521u;
    b = (b + a) % 65521u;
  }
  for (std::size_t offset = 0; offset < raw.size() || offset == 0; offset += 65535) {
    const std::size_t length = std::min<std::size_t>(65535, raw.size() - offset);
    zlib.push_back(offset + length >= raw.size() ? 1 : 0);
    put(zlib, static_cast<std::uint16_t>(length));
    put(zlib, static_cast<std::uint16_t>(~length & 0xFFFFu));
    zlib.insert(zlib.end(), raw.begin() + static_cast<std::ptrdiff_t>(offset),
                raw.begin() + static_cast<std::ptrdiff_t>(offset + length));
    if (raw.empty()) break;
  }
  put_be32(zlib, (b << 16) | a);
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  Bytes header;
  put_be32(header, static_cast<std::uint32_t>(picture.width));
  put_be32(header, static_cast<std::uint32_t>(picture.height));
  header.insert(header.end(), {8, 6, 0, 0, 0});  // 8-bit RGBA, deflate, adaptive filtering, no interlace
  png_chunk(png, "IHDR", header);
  png_chunk(png, "IDAT", zlib);
  png_chunk(png, "IEND", {});
  return png;
}

std::string base64(const Bytes& bytes) {
  static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (static_cast<std::uint32_t>(bytes[i]) << 16) |
                            (i + 1 < bytes.size() ? static_cast<std::uint32_t>(bytes[i + 1]) << 8 : 0u) |
                            (i + 2 < bytes.size() ? static_cast<std::uint32_t>(bytes[i + 2]) : 0u);
    out += alphabet[(n >> 18) & 63];
    out += alphabet[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? alphabet[n & 63] : '=';
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Colour and textures: glTF's definitions

double srgb_to_linear(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

// Linear RGB and alpha of one texel (base colour and emissive textures are sRGB; alpha is linear).
glm::dvec4 texel(const Picture& picture, int x, int y) {
  const std::uint8_t* p = picture.at(x, y);
  return {srgb_to_linear(p[0] / 255.0), srgb_to_linear(p[1] / 255.0), srgb_to_linear(p[2] / 255.0), p[3] / 255.0};
}

// Seeded pseudo-random texels: no two neighbours alike, so a misplaced lookup shows.
Picture random_picture(int width, int height, unsigned seed, bool random_alpha = false) {
  Picture picture{width, height, {}};
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> channel(16, 239);
  for (int i = 0; i < width * height; ++i) {
    for (int c = 0; c < 3; ++c) picture.rgba.push_back(static_cast<std::uint8_t>(channel(random)));
    picture.rgba.push_back(random_alpha ? static_cast<std::uint8_t>(channel(random)) : 255);
  }
  return picture;
}

Picture checker_picture(int size) {
  Picture picture{size, size, {}};
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::uint8_t v = (x + y) % 2 ? 255 : 0;
      picture.rgba.insert(picture.rgba.end(), {v, v, v, 255});
    }
  }
  return picture;
}

struct SamplerModel {
  int mag = gl_linear;
  int min = gl_linear_mipmap_linear;
  int wrap_s = gl_repeat;
  int wrap_t = gl_repeat;
};

int wrap_index(int i, int n, int mode) {
  if (mode == gl_clamp_to_edge) return std::clamp(i, 0, n - 1);
  if (mode == gl_mirrored_repeat) {
    const int m = ((i % (2 * n)) + 2 * n) % (2 * n);
    return m < n ? m : 2 * n - 1 - m;
  }
  return ((i % n) + n) % n;
}

// The texture's linear RGBA at `uv` under magnification (level 0), as OpenGL filters an sRGB texture: the
// texels are decoded first, then filtered. glTF's UV (0,0) is the picture's top-left corner. Nullopt where
// nearest filtering sits too close to a texel boundary to be decided.
std::optional<glm::dvec4> sample(const Picture& picture, const SamplerModel& sampler, glm::dvec2 uv, int filter) {
  const double x = uv.x * picture.width, y = uv.y * picture.height;
  if (filter == gl_nearest) {
    const double fx = x - std::floor(x), fy = y - std::floor(y);
    if (std::min(fx, 1 - fx) < texel_boundary_margin || std::min(fy, 1 - fy) < texel_boundary_margin)
      return std::nullopt;
    return texel(picture, wrap_index(static_cast<int>(std::floor(x)), picture.width, sampler.wrap_s),
                 wrap_index(static_cast<int>(std::floor(y)), picture.height, sampler.wrap_t));
  }
  const double sx = x - 0.5, sy = y - 0.5;
  const int x0 = static_cast<int>(std::floor(sx)), y0 = static_cast<int>(std::floor(sy));
  const double fx = sx - x0, fy = sy - y0;
  const auto at = [&](int dx, int dy) {
    return texel(picture, wrap_index(x0 + dx, picture.width, sampler.wrap_s),
                 wrap_index(y0 + dy, picture.height, sampler.wrap_t));
  };
  return glm::mix(glm::mix(at(0, 0), at(1, 0), fx), glm::mix(at(0, 1), at(1, 1), fx), fy);
}

std::optional<glm::dvec4> sample_magnified(const Picture& picture, const SamplerModel& sampler, glm::dvec2 uv) {
  return sample(picture, sampler, uv, sampler.mag);
}

// KHR_texture_transform: T(offset) R(rotation) S(scale) on (u, v, 1), with the rotation as every
// implementation and the sample model apply it (u' = cos u + sin v, v' = -sin u + cos v: counter-clockwise in
// glTF's V-down UV space). The GLSL listing in the extension's README has it transposed; see
// KhronosGroup/glTF#1563.
glm::dvec2 texture_transform(glm::dvec2 uv, glm::dvec2 offset, double rotation, glm::dvec2 scale) {
  const glm::dvec2 scaled = uv * scale;
  const double c = std::cos(rotation), s = std::sin(rotation);
  return glm::dvec2(c * scaled.x + s * scaled.y, -s * scaled.x + c * scaled.y) + offset;
}

// glTF's normalised integers: what a reader gets back from the stored value.
double normalized_max(int component) {
  switch (component) {
    case gl_byte:
      return 127.0;
    case gl_unsigned_byte:
      return 255.0;
    case gl_short:
      return 32767.0;
    case gl_unsigned_short:
      return 65535.0;
    default:
      return 1.0;
  }
}
double quantized(double value, int component) {
  const double max = normalized_max(component);
  return std::max(std::round(value * max) / max, -1.0);
}

// ---------------------------------------------------------------------------------------------------------
// The document

// gltf: .gltf with an external .bin; gltf_embedded: .gltf with a data: URI buffer; glb: the buffer in the BIN
// chunk; glb_without_bin: a GLB whose buffer is an external .bin.
enum class Container { gltf, gltf_embedded, glb, glb_without_bin };
enum class ImageStore { file, data_uri, buffer_view };

json vec(glm::dvec2 v) {
  return json::array({v.x, v.y});
}
json vec(glm::dvec3 v) {
  return json::array({v.x, v.y, v.z});
}
json vec(glm::dvec4 v) {
  return json::array({v.x, v.y, v.z, v.w});
}
json quat(const glm::dquat& q) {
  return json::array({q.x, q.y, q.z, q.w});
}
json mat(const glm::dmat4& m) {
  json out = json::array();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) out.push_back(m[c][r]);
  }
  return out;
}

class Document {
 public:
  explicit Document(std::string stem) : stem_(std::move(stem)) {
    doc["asset"] = {{"version", "2.0"}, {"generator", "glint tests/gltf/fixture_generator.cpp"}};
  }

  json doc;

  const std::string& stem() const { return stem_; }

  int add(const char* array, json object) {
    json& list = doc[array];
    if (list.is_null()) list = json::array();
    list.push_back(std::move(object));
    return static_cast<int>(list.size()) - 1;
  }

  void use_extension(const std::string& name) {
    json& used = doc["extensionsUsed"];
    if (used.is_null()) used = json::array();
    if (std::find(used.begin(), used.end(), name) == used.end()) used.push_back(name);
  }

  int view(const Bytes& data, std::optional<int> target, int stride = 0) {
    pad_to(bin_, 4);
    json v = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", data.size()}};
    if (stride) v["byteStride"] = stride;
    if (target) v["target"] = *target;
    bin_.insert(bin_.end(), data.begin(), data.end());
    return add("bufferViews", v);
  }

  int accessor(std::optional<int> view, std::size_t offset, int component, std::size_t count, const char* type,
               json extra = json::object()) {
    json a = json::object();
    if (view) a["bufferView"] = *view;
    if (view && offset) a["byteOffset"] = offset;
    a["componentType"] = component;
    a["count"] = count;
    a["type"] = type;
    for (auto& [key, value] : extra.items()) a[key] = value;
    return add("accessors", a);
  }

  // Float attributes, one element per entry; min/max are what the validator requires of POSITION.
  template <class V>
  int floats(const std::vector<V>& values, const char* type, std::optional<int> target = gl_array_buffer,
             bool bounds = true) {
    Bytes data;
    constexpr int n = V::length();
    json min = json::array(), max = json::array();
    for (int c = 0; c < n; ++c) {
      float low = INFINITY, high = -INFINITY;
      for (const V& v : values) {
        low = std::min(low, static_cast<float>(v[c]));
        high = std::max(high, static_cast<float>(v[c]));
      }
      min.push_back(low);
      max.push_back(high);
    }
    for (const V& v : values) {
      for (int c = 0; c < n; ++c) put(data, static_cast<float>(v[c]));
    }
    json extra = json::object();
    if (bounds) extra = {{"min", min}, {"max", max}};
    return accessor(view(data, target), 0, gl_float, values.size(), type, extra);
  }

  int scalars(const std::vector<double>& values, bool bounds = true) {
    std::vector<glm::dvec1> wrapped;
    for (double v : values) wrapped.emplace_back(v);
    return floats(wrapped, "SCALAR", std::nullopt, bounds);
  }

  int indices(const std::vector<std::uint32_t>& values, int component) {
    Bytes data;
    for (std::uint32_t v : values) {
      if (component == gl_unsigned_byte) put(data, static_cast<std::uint8_t>(v));
      if (component == gl_unsigned_short) put(data, static_cast<std::uint16_t>(v));
      if (component == gl_unsigned_int) put(data, v);
    }
    return accessor(view(data, gl_element_array_buffer), 0, component, values.size(), "SCALAR");
  }

  // Normalised integer elements (values in [0, 1], or [-1, 1] for signed types), each padded to 4 bytes
  // (glTF: vertex attribute elements are 4-byte aligned) with the byteStride that padding needs.
  int normalized(const std::vector<std::vector<double>>& elements, int component, const char* type,
                 std::optional<int> target = gl_array_buffer) {
    const std::size_t size = component == gl_byte || component == gl_unsigned_byte ? 1 : 2;
    const std::size_t element = size * elements.front().size();
    const std::size_t stride = target ? (element + 3) / 4 * 4 : element;
    Bytes data;
    for (const auto& values : elements) {
      for (double v : values) {
        const double stored = std::round(v * normalized_max(component));
        if (component == gl_byte) put(data, static_cast<std::int8_t>(stored));
        if (component == gl_unsigned_byte) put(data, static_cast<std::uint8_t>(stored));
        if (component == gl_short) put(data, static_cast<std::int16_t>(stored));
        if (component == gl_unsigned_short) put(data, static_cast<std::uint16_t>(stored));
      }
      while (data.size() % stride != 0) data.push_back(0);
    }
    const int v = view(data, target, stride != element ? static_cast<int>(stride) : 0);
    return accessor(v, 0, component, elements.size(), type, {{"normalized", true}});
  }

  int image(const Picture& picture, ImageStore store) {
    const Bytes png = encode_png(picture);
    const int index = doc.contains("images") ? static_cast<int>(doc["images"].size()) : 0;
    switch (store) {
      case ImageStore::file: {
        const std::string name = fmt::format("{}_{}.png", stem_, index);
        files_.emplace_back(name, png);
        return add("images", {{"uri", name}});
      }
      case ImageStore::data_uri:
        return add("images", {{"uri", "data:image/png;base64," + base64(png)}});
      case ImageStore::buffer_view:
        return add("images", {{"bufferView", view(png, std::nullopt)}, {"mimeType", "image/png"}});
    }
    return -1;
  }

  int texture(int image, std::optional<SamplerModel> sampler = std::nullopt) {
    json t = {{"source", image}};
    if (sampler) {
      t["sampler"] = add("samplers", {{"magFilter", sampler->mag},
                                      {"minFilter", sampler->min},
                                      {"wrapS", sampler->wrap_s},
                                      {"wrapT", sampler->wrap_t}});
    }
    return add("textures", t);
  }

  // Writes STEM.gltf or STEM.glb (and the files it refers to) and returns the main file's name.
  std::string write(const fs::path& folder, Container container) const {
    json out = doc;
    Bytes bin = bin_;
    pad_to(bin, 4);
    if (!bin.empty()) {
      json buffer = {{"byteLength", bin.size()}};
      if (container == Container::gltf || container == Container::glb_without_bin) {
        buffer["uri"] = stem_ + ".bin";
        write_file(folder / (stem_ + ".bin"), bin);
      } else if (container == Container::gltf_embedded) {
        buffer["uri"] = "data:application/octet-stream;base64," + base64(bin);
      }
      out["buffers"] = json::array({buffer});
    }
    for (const auto& [name, bytes] : files_) write_file(folder / name, bytes);
    const std::string text = out.dump(1);
    if (container == Container::gltf || container == Container::gltf_embedded) {
      write_file(folder / (stem_ + ".gltf"), Bytes(text.begin(), text.end()));
      return stem_ + ".gltf";
    }
    Bytes json_chunk(text.begin(), text.end());
    pad_to(json_chunk, 4, ' ');
    const bool with_bin = container == Container::glb && !bin.empty();
    Bytes glb;
    put(glb, std::uint32_t{0x46546C67});  // "glTF"
    put(glb, std::uint32_t{2});
    put(glb, static_cast<std::uint32_t>(12 + 8 + json_chunk.size() + (with_bin ? 8 + bin.size() : 0)));
    put(glb, static_cast<std::uint32_t>(json_chunk.size()));
    put(glb, std::uint32_t{0x4E4F534A});  // "JSON"
    glb.insert(glb.end(), json_chunk.begin(), json_chunk.end());
    if (with_bin) {
      put(glb, static_cast<std::uint32_t>(bin.size()));
      put(glb, std::uint32_t{0x004E4942});  // "BIN\0"
      glb.insert(glb.end(), bin.begin(), bin.end());
    }
    write_file(folder / (stem_ + ".glb"), glb);
    return stem_ + ".glb";
  }

 private:
  static void write_file(const fs::path& path, const Bytes& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + path.string());
  }

  std::string stem_;
  Bytes bin_;
  std::vector<std::pair<std::string, Bytes>> files_;
};

// ---------------------------------------------------------------------------------------------------------
// Meshes, materials, lights, cameras

struct MeshData {
  std::vector<glm::dvec3> positions;
  std::vector<glm::dvec3> normals;  // empty: none (flat normals for triangles, unlit points and lines)
  std::vector<glm::dvec2> uvs;      // TEXCOORD_0, float
  std::vector<glm::dvec2> uvs1;     // TEXCOORD_1, float
  std::vector<glm::dvec3> colors;   // COLOR_0, float VEC3
  std::vector<std::uint32_t> indices;
  int index_component = gl_unsigned_short;
  int mode = mode_triangles;
  int material = -1;
};

json primitive_json(Document& d, const MeshData& m) {
  json attributes = {{"POSITION", d.floats(m.positions, "VEC3")}};
  if (!m.normals.empty()) attributes["NORMAL"] = d.floats(m.normals, "VEC3", gl_array_buffer, false);
  if (!m.uvs.empty()) attributes["TEXCOORD_0"] = d.floats(m.uvs, "VEC2", gl_array_buffer, false);
  if (!m.uvs1.empty()) attributes["TEXCOORD_1"] = d.floats(m.uvs1, "VEC2", gl_array_buffer, false);
  if (!m.colors.empty()) attributes["COLOR_0"] = d.floats(m.colors, "VEC3", gl_array_buffer, false);
  json primitive = {{"attributes", attributes}};
  if (!m.indices.empty()) primitive["indices"] = d.indices(m.indices, m.index_component);
  if (m.mode != mode_triangles) primitive["mode"] = m.mode;
  if (m.material >= 0) primitive["material"] = m.material;
  return primitive;
}

int add_mesh(Document& d, const MeshData& m) {
  return d.add("meshes", {{"primitives", json::array({primitive_json(d, m)})}});
}

// A parallelogram: corners origin, origin + s, origin + s + t, origin + t; its front faces the side that
// s x t points to.
struct Quad {
  glm::dvec3 origin, s, t;
  std::vector<glm::dvec3> corners() const { return {origin, origin + s, origin + s + t, origin + t}; }
  glm::dvec3 at(double a, double b) const { return origin + a * s + b * t; }
};

Quad rect(glm::dvec2 low, glm::dvec2 high, double z = 0.0) {
  return {{low.x, low.y, z}, {high.x - low.x, 0, 0}, {0, high.y - low.y, 0}};
}

// The UV of each corner of a quad: affine, uv(a, b) = origin + a s + b t.
struct UvMap {
  glm::dvec2 origin{0.0, 1.0}, s{1.0, 0.0}, t{0.0, -1.0};  // default: the picture upright on the quad
  glm::dvec2 at(double a, double b) const { return origin + a * s + b * t; }
  std::vector<glm::dvec2> corners() const { return {at(0, 0), at(1, 0), at(1, 1), at(0, 1)}; }
};

MeshData quad_mesh(const Quad& q, int material, bool with_uv = false, UvMap uv = {}) {
  MeshData m;
  m.positions = q.corners();
  const glm::dvec3 n = glm::normalize(glm::cross(q.s, q.t));
  m.normals.assign(4, n);
  if (with_uv) m.uvs = uv.corners();
  m.indices = {0, 1, 2, 0, 2, 3};
  m.material = material;
  return m;
}

json pbr(glm::dvec4 base, std::optional<int> texture = std::nullopt) {
  json p = {{"baseColorFactor", vec(base)}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
  if (texture) p["baseColorTexture"] = {{"index", *texture}};
  return p;
}

// Base colour black, so the pixel is the emissive colour whatever the lights.
int emissive_material(Document& d, glm::dvec3 color, json extra = json::object()) {
  json m = {{"pbrMetallicRoughness", pbr({0, 0, 0, 1})}, {"emissiveFactor", vec(color)}};
  for (auto& [key, value] : extra.items()) m[key] = value;
  return d.add("materials", m);
}

// Deformed meshes may fold; culling is double_sided.gltf's subject, not theirs.
const json two_sided = {{"doubleSided", true}};

int lit_material(Document& d, glm::dvec4 base, std::optional<int> texture = std::nullopt, json extra = json::object()) {
  json m = {{"pbrMetallicRoughness", pbr(base, texture)}};
  for (auto& [key, value] : extra.items()) m[key] = value;
  return d.add("materials", m);
}

int add_light(Document& d, json light) {
  d.use_extension("KHR_lights_punctual");
  json& lights = d.doc["extensions"]["KHR_lights_punctual"]["lights"];
  if (lights.is_null()) lights = json::array();
  lights.push_back(std::move(light));
  return static_cast<int>(lights.size()) - 1;
}

// A white directional light travelling down -Z with intensity 1: a surface facing +Z shows its base colour.
int add_frontal_light(Document& d) {
  const int light = add_light(d, {{"type", "directional"}, {"color", {1.0, 1.0, 1.0}}, {"intensity", 1.0}});
  return d.add("nodes", {{"name", "frontal light"}, {"extensions", {{"KHR_lights_punctual", {{"light", light}}}}}});
}
constexpr double frontal_light = 1.0;  // what add_frontal_light gives a surface facing +Z: colour x intensity x cos 0

// ---------------------------------------------------------------------------------------------------------
// Projection: the fixture's own camera, as glTF defines it

struct View {
  glm::dmat4 clip_from_world{1.0};
  int width = 64, height = 64;
  bool orthographic = true;

  glm::dvec2 pixel(const glm::dvec3& p) const {
    const glm::dvec4 clip = clip_from_world * glm::dvec4(p, 1.0);
    const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
    return {(ndc.x + 1.0) * 0.5 * width, (1.0 - ndc.y) * 0.5 * height};
  }
};

View orthographic_view(const glm::dmat4& camera_world, double xmag, double ymag, double znear, double zfar, int width,
                       int height) {
  View v;
  v.clip_from_world = glm::ortho(-xmag, xmag, -ymag, ymag, znear, zfar) * glm::inverse(camera_world);
  v.width = width;
  v.height = height;
  return v;
}

View perspective_view(const glm::dmat4& camera_world, double yfov, double znear, double zfar, int width, int height) {
  View v;
  v.clip_from_world =
      glm::perspective(yfov, static_cast<double>(width) / height, znear, zfar) * glm::inverse(camera_world);
  v.width = width;
  v.height = height;
  v.orthographic = false;
  return v;
}

// The stage most fixtures share: an orthographic camera on +Z looking down -Z at [-xmag, xmag] x [-ymag, ymag],
// the render's aspect ratio equal to the camera's.
struct Stage {
  View view;
  int camera_node = -1;
};

Stage orthographic_stage(Document& d, double xmag = 1.0, double ymag = 1.0, int width = 64, int height = 64) {
  const double znear = 1.0, zfar = 10.0;
  const glm::dvec3 position(0, 0, 5);
  const int camera =
      d.add("cameras", {{"type", "orthographic"},
                        {"name", "front"},
                        {"orthographic", {{"xmag", xmag}, {"ymag", ymag}, {"znear", znear}, {"zfar", zfar}}}});
  Stage stage;
  stage.camera_node = d.add("nodes", {{"name", "camera"}, {"camera", camera}, {"translation", vec(position)}});
  stage.view = orthographic_view(glm::translate(glm::dmat4(1.0), position), xmag, ymag, znear, zfar, width, height);
  return stage;
}

void add_scene(Document& d, const std::vector<int>& nodes) {
  d.add("scenes", {{"nodes", nodes}});
  d.doc["scene"] = 0;
}

// ---------------------------------------------------------------------------------------------------------
// Expectations

json pixel_points(const View& view, const std::vector<glm::dvec3>& world) {
  json points = json::array();
  for (const auto& p : world) points.push_back(vec(view.pixel(p)));
  return points;
}

json shape(const char* kind, const std::string& label, const std::vector<std::string>& needs) {
  json s = {{"kind", kind}, {"label", label}};
  if (!needs.empty()) s["needs"] = needs;
  return s;
}

json polygon(const std::string& label, const View& view, const std::vector<glm::dvec3>& world, glm::dvec3 color,
             const std::vector<std::string>& needs = {}) {
  json s = shape("polygon", label, needs);
  s["points"] = pixel_points(view, world);
  s["color"] = vec(color);
  return s;
}

json triangles(const std::string& label, const View& view, const std::vector<glm::dvec3>& vertices,
               const std::vector<std::uint32_t>& indices, glm::dvec3 color,
               const std::vector<std::string>& needs = {}) {
  json s = shape("triangles", label, needs);
  json list = json::array();
  for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
    list.push_back(pixel_points(view, {vertices[indices[i]], vertices[indices[i + 1]], vertices[indices[i + 2]]}));
  }
  s["triangles"] = list;
  s["color"] = vec(color);
  return s;
}

json point(const std::string& label, const View& view, glm::dvec3 at, glm::dvec3 color) {
  json s = shape("point", label, {});
  s["at"] = vec(view.pixel(at));
  s["color"] = vec(color);
  return s;
}

json segment(const std::string& label, const View& view, glm::dvec3 from, glm::dvec3 to, glm::dvec3 color) {
  json s = shape("segment", label, {});
  s["from"] = vec(view.pixel(from));
  s["to"] = vec(view.pixel(to));
  s["color"] = vec(color);
  return s;
}

double distance_to_segment(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double t = glm::dot(ab, ab) > 0 ? std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// Per-pixel colours over a quad seen by an orthographic camera: for each pixel centre well inside the
// quad's image, `color_at(a, b)` at the quad parameters (a, b) that centre sees (nullopt: not decidable, skip).
json surface(const std::string& label, const View& view, const Quad& quad,
             const std::function<std::optional<glm::dvec3>(double, double)>& color_at,
             const std::vector<std::string>& needs = {}) {
  if (!view.orthographic) throw std::logic_error("surface expectations need an orthographic view");
  const glm::dvec2 o = view.pixel(quad.origin), ps = view.pixel(quad.at(1, 0)) - o, pt = view.pixel(quad.at(0, 1)) - o;
  const double det = ps.x * pt.y - ps.y * pt.x;
  std::vector<glm::dvec2> corners;
  for (const auto& c : quad.corners()) corners.push_back(view.pixel(c));
  json pixels = json::array();
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      const glm::dvec2 c(x + 0.5, y + 0.5), d = c - o;
      const double a = (d.x * pt.y - d.y * pt.x) / det, b = (ps.x * d.y - ps.y * d.x) / det;
      if (a <= 0 || a >= 1 || b <= 0 || b >= 1) continue;
      bool near_edge = false;
      for (std::size_t i = 0; i < 4; ++i)
        near_edge |= distance_to_segment(c, corners[i], corners[(i + 1) % 4]) < edge_margin_px;
      if (near_edge) continue;
      if (const auto color = color_at(a, b)) pixels.push_back({x, y, color->x, color->y, color->z});
    }
  }
  json s = shape("pixels", label, needs);
  s["region"] = pixel_points(view, quad.corners());
  s["pixels"] = pixels;
  return s;
}

json render_case(const std::string& label, const View& view, json shapes, json options = json::object()) {
  return {{"label", label},
          {"options", options},
          {"width", view.width},
          {"height", view.height},
          {"background", vec(background_color)},
          {"shapes", shapes}};
}

struct Fixture {
  std::string file;
  std::string description;
  json renders = json::array();
  std::vector<std::string> needs;  // of the whole fixture: loading or rendering fails without them
};

// ---------------------------------------------------------------------------------------------------------
// Fixtures: buffers and images

// The same two shapes from a .bin, a data: URI, a GLB's BIN chunk and a GLB without one.
Fixture buffers(const fs::path& folder, const std::string& stem, Container container, const std::string& how) {
  Document d(stem);
  Stage stage = orthographic_stage(d);
  const glm::dvec3 quad_color(0.9, 0.3, 0.1), triangle_color(0.1, 0.6, 0.9);
  const Quad q = rect({-0.8, -0.7}, {-0.2, 0.6});
  const int quad = add_mesh(d, quad_mesh(q, emissive_material(d, quad_color)));
  MeshData tri;
  tri.positions = {{0.1, -0.6, 0}, {0.8, -0.6, 0}, {0.1, 0.7, 0}};
  tri.indices = {0, 1, 2};
  tri.index_component = gl_unsigned_int;
  tri.material = emissive_material(d, triangle_color);
  const int triangle = add_mesh(d, tri);
  add_scene(d, {stage.camera_node, d.add("nodes", {{"mesh", quad}}), d.add("nodes", {{"mesh", triangle}})});
  Fixture f;
  f.file = d.write(folder, container);
  f.description = fmt::format(
      "geometry read from {}: the quad and the triangle cover the pixel polygons their vertices project to "
      "under the orthographic camera, in their emissive colours; every other pixel is background",
      how);
  f.renders.push_back(render_case("default", stage.view,
                                  {polygon("quad", stage.view, q.corners(), quad_color),
                                   polygon("triangle", stage.view, tri.positions, triangle_color)}));
  return f;
}

// A textured quad lit head-on: each pixel is the bilinearly filtered, sRGB-decoded texel colour at its UV.
Fixture images(const fs::path& folder, const std::string& stem, Container container, ImageStore store,
               const std::string& how) {
  Document d(stem);
  Stage stage = orthographic_stage(d);
  const Picture picture = random_picture(4, 4, 7);
  const int texture = d.texture(d.image(picture, store));
  const Quad q = rect({-0.75, -0.75}, {0.75, 0.75});
  const UvMap uv;
  const int mesh = add_mesh(d, quad_mesh(q, lit_material(d, {1, 1, 1, 1}, texture), true, uv));
  add_scene(d, {stage.camera_node, add_frontal_light(d), d.add("nodes", {{"mesh", mesh}})});
  Fixture f;
  f.file = d.write(folder, container);
  f.description = fmt::format(
      "a 4x4 texture from {}, upright on a quad lit head-on by a white directional light: every pixel inside is "
      "the texture's bilinear sample (sRGB-decoded texels, repeat wrap) at the UV the quad maps there, glTF's "
      "UV (0,0) being the picture's top-left corner",
      how);
  if (store != ImageStore::file) f.needs.push_back("embedded_images");
  f.renders.push_back(render_case("default", stage.view,
                                  {surface("textured quad", stage.view, q,
                                           [&](double a, double b) -> std::optional<glm::dvec3> {
                                             const auto c = sample_magnified(picture, SamplerModel{}, uv.at(a, b));
                                             return glm::dvec3(*c) * frontal_light;
                                           },
                                           {"gltf_image_orientation"})}));
  return f;
}

// ---------------------------------------------------------------------------------------------------------
// Fixtures: accessors

// COLOR_0 and TEXCOORD_0 in every component type glTF allows for them, and indices in u8/u16/u32.
Fixture component_types(const fs::path& folder) {
  Document d("component_types");
  Stage stage = orthographic_stage(d, 1.5, 1.0, 96, 64);
  const Picture picture = random_picture(4, 4, 11);
  const int texture = d.texture(d.image(picture, ImageStore::file));
  const int plain = lit_material(d, {1, 1, 1, 1});
  const int textured = lit_material(d, {1, 1, 1, 1}, texture);
  std::vector<int> nodes = {stage.camera_node, add_frontal_light(d)};
  json shapes = json::array();
  const int index_types[] = {gl_unsigned_byte, gl_unsigned_short, gl_unsigned_int};
  struct Case {
    const char* label;
    const char* attribute;
    int component;  // gl_float: float
    const char* type;
  };
  const Case cases[] = {
      {"COLOR_0 float VEC3", "COLOR_0", gl_float, "VEC3"},
      {"COLOR_0 unsigned byte normalized VEC4", "COLOR_0", gl_unsigned_byte, "VEC4"},
      {"COLOR_0 unsigned short normalized VEC4", "COLOR_0", gl_unsigned_short, "VEC4"},
      {"COLOR_0 unsigned byte normalized VEC3 (byteStride 4)", "COLOR_0", gl_unsigned_byte, "VEC3"},
      {"TEXCOORD_0 unsigned byte normalized (byteStride 4)", "TEXCOORD_0", gl_unsigned_byte, "VEC2"},
      {"TEXCOORD_0 unsigned short normalized", "TEXCOORD_0", gl_unsigned_short, "VEC2"},
  };
  const glm::dvec3 colors[] = {{0.8, 0.5, 0.2}, {0.3, 0.7, 0.9}, {0.95, 0.25, 0.55}, {0.45, 0.85, 0.35}};
  for (int i = 0; i < 6; ++i) {
    const Case& c = cases[i];
    const double x0 = -1.5 + (i % 3) * 1.0, y0 = i < 3 ? 0.0 : -1.0;
    const Quad q = rect({x0 + 0.1, y0 + 0.1}, {x0 + 0.9, y0 + 0.9});
    const bool is_color = std::string(c.attribute) == "COLOR_0";
    json attributes = {{"POSITION", d.floats(q.corners(), "VEC3")},
                       {"NORMAL", d.floats(std::vector<glm::dvec3>(4, {0, 0, 1}), "VEC3", gl_array_buffer, false)}};
    glm::dvec3 color(1.0);
    UvMap uv{{0.25, 1.0}, {0.5, 0.0}, {0.0, -1.0}};  // the middle half of the picture: wrong scaling shows
    if (is_color) {
      color = colors[i];
      const bool four = std::string(c.type) == "VEC4";
      if (c.component == gl_float) {
        attributes["COLOR_0"] = d.floats(std::vector<glm::dvec3>(4, color), "VEC3", gl_array_buffer, false);
      } else {
        for (int k = 0; k < 3; ++k) color[k] = quantized(color[k], c.component);
        std::vector<double> element = {colors[i].x, colors[i].y, colors[i].z};
        if (four) element.push_back(1.0);
        attributes["COLOR_0"] = d.normalized(std::vector<std::vector<double>>(4, element), c.component, c.type);
      }
    } else {
      std::vector<std::vector<double>> elements;
      for (const auto& corner : uv.corners()) elements.push_back({corner.x, corner.y});
      attributes["TEXCOORD_0"] = d.normalized(elements, c.component, "VEC2");
      // What a reader decodes: the map through the quantised corners.
      UvMap decoded;
      const auto stored = [&](glm::dvec2 v) {
        return glm::dvec2(quantized(v.x, c.component), quantized(v.y, c.component));
      };
      decoded.origin = stored(uv.at(0, 0));
      decoded.s = stored(uv.at(1, 0)) - decoded.origin;
      decoded.t = stored(uv.at(0, 1)) - decoded.origin;
      uv = decoded;
    }
    const int index_type = index_types[i % 3];
    json primitive = {{"attributes", attributes},
                      {"indices", d.indices({0, 1, 2, 0, 2, 3}, index_type)},
                      {"material", is_color ? plain : textured}};
    const int mesh = d.add("meshes", {{"name", c.label}, {"primitives", json::array({primitive})}});
    nodes.push_back(d.add("nodes", {{"mesh", mesh}}));
    const std::string label = fmt::format("{}, indices {}", c.label,
                                          index_type == gl_unsigned_byte    ? "u8"
                                          : index_type == gl_unsigned_short ? "u16"
                                                                            : "u32");
    if (is_color) {
      shapes.push_back(polygon(label, stage.view, q.corners(), color * frontal_light, {"vertex_colors"}));
    } else {
      shapes.push_back(surface(label, stage.view, q,
                               [&, uv](double a, double b) -> std::optional<glm::dvec3> {
                                 return glm::dvec3(*sample_magnified(picture, SamplerModel{}, uv.at(a, b))) *
                                        frontal_light;
                               },
                               {"gltf_image_orientation"}));
    }
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "six quads lit head-on: four with COLOR_0 as float VEC3, normalized ubyte VEC4, normalized ushort VEC4 and "
      "normalized ubyte VEC3 (padded to byteStride 4) show white x the decoded colour; two with TEXCOORD_0 as "
      "normalized ubyte (byteStride 4) and ushort show the middle half of a 4x4 texture at the decoded UVs; "
      "indices alternate u8, u16, u32. Signed byte and short, glTF's other two types, are animation outputs "
      "(see animation.gltf).";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

// POSITION and NORMAL interleaved in two layouts, one with unused bytes in its stride: a lit quad's colour
// is base x cos(N, L), so a normal read from the wrong bytes shows.
Fixture interleaved(const fs::path& folder) {
  Document d("interleaved");
  Stage stage = orthographic_stage(d);
  const glm::dvec3 base(0.9, 0.7, 0.5);
  const int material = lit_material(d, {base, 1.0});
  const Quad quads[] = {rect({-0.9, 0.1}, {-0.1, 0.9}), rect({0.1, 0.1}, {0.9, 0.9}), rect({-0.5, -0.9}, {0.5, -0.1})};
  const glm::dvec3 normals[] = {{0, 0, 1}, {0, 0.6, 0.8}, {0, -0.28, 0.96}};
  // Layout 1: position, normal, 8 filler bytes (stride 32), quads 0 and 1 one after the other.
  Bytes first;
  for (int q = 0; q < 2; ++q) {
    for (const auto& p : quads[q].corners()) {
      for (int c = 0; c < 3; ++c) put(first, static_cast<float>(p[c]));
      for (int c = 0; c < 3; ++c) put(first, static_cast<float>(normals[q][c]));
      for (int k = 0; k < 8; ++k) first.push_back(0xAB);
    }
  }
  const int view1 = d.view(first, gl_array_buffer, 32);
  // Layout 2: normal first, then position (stride 24).
  Bytes second;
  for (const auto& p : quads[2].corners()) {
    for (int c = 0; c < 3; ++c) put(second, static_cast<float>(normals[2][c]));
    for (int c = 0; c < 3; ++c) put(second, static_cast<float>(p[c]));
  }
  const int view2 = d.view(second, gl_array_buffer, 24);
  const int indices = d.indices({0, 1, 2, 0, 2, 3}, gl_unsigned_short);
  const auto bounds = [](const Quad& q) {
    glm::dvec3 low(INFINITY), high(-INFINITY);
    for (const auto& p : q.corners()) {
      low = glm::min(low, glm::dvec3(glm::vec3(p)));
      high = glm::max(high, glm::dvec3(glm::vec3(p)));
    }
    return json{{"min", vec(low)}, {"max", vec(high)}};
  };
  std::vector<int> nodes = {stage.camera_node, add_frontal_light(d)};
  json shapes = json::array();
  for (int q = 0; q < 3; ++q) {
    const int view = q < 2 ? view1 : view2;
    const std::size_t base_offset = q == 1 ? 4 * 32 : 0;
    const int position = d.accessor(view, base_offset + (q < 2 ? 0 : 12), gl_float, 4, "VEC3", bounds(quads[q]));
    const int normal = d.accessor(view, base_offset + (q < 2 ? 12 : 0), gl_float, 4, "VEC3");
    json primitive = {
        {"attributes", {{"POSITION", position}, {"NORMAL", normal}}}, {"indices", indices}, {"material", material}};
    nodes.push_back(d.add("nodes", {{"mesh", d.add("meshes", {{"primitives", json::array({primitive})}})}}));
    const double cosine = glm::dot(glm::normalize(normals[q]), glm::dvec3(0, 0, 1));
    shapes.push_back(polygon(fmt::format("quad {} (N.L = {})", q, cosine), stage.view, quads[q].corners(),
                             base * frontal_light * cosine));
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "three quads whose POSITION and NORMAL share interleaved bufferViews (stride 32 with 8 unused bytes, two "
      "quads at different accessor offsets; stride 24 with the normal first): each covers its projected "
      "polygon in base colour x N.L under a white light travelling down -Z";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

// Sparse POSITION accessors with u8, u16 and u32 indices, one of them without a bufferView (zeros).
Fixture sparse(const fs::path& folder) {
  Document d("sparse");
  Stage stage = orthographic_stage(d);
  std::vector<int> nodes = {stage.camera_node};
  json shapes = json::array();
  struct Case {
    const char* label;
    std::vector<glm::dvec3> base;  // empty: no bufferView, all zeros
    std::vector<std::uint32_t> targets;
    std::vector<glm::dvec3> values;
    int index_component;
    glm::dvec3 color;
  };
  const std::vector<Case> cases = {
      {"u8 sparse indices over a bufferView",
       {{-0.9, 0.1, 0}, {-0.2, 0.1, 0}, {-0.2, 0.9, 0}, {-0.9, 0.9, 0}},
       {2, 3},
       {{-0.4, 0.5, 0}, {-0.9, 0.7, 0}},
       gl_unsigned_byte,
       {0.9, 0.4, 0.1}},
      {"u16 sparse indices, no bufferView (vertex 0 stays at the origin)",
       {},
       {1, 2, 3},
       {{0.8, 0, 0}, {0.8, 0.8, 0}, {0.2, 0.7, 0}},
       gl_unsigned_short,
       {0.2, 0.8, 0.3}},
      {"u32 sparse indices over a bufferView",
       {{-0.9, -0.9, 0}, {-0.1, -0.9, 0}, {-0.1, -0.2, 0}, {-0.9, -0.2, 0}},
       {1},
       {{0.4, -0.8, 0}},
       gl_unsigned_int,
       {0.3, 0.4, 0.95}},
  };
  for (const Case& c : cases) {
    std::vector<glm::dvec3> final_positions = c.base.empty() ? std::vector<glm::dvec3>(4, glm::dvec3(0.0)) : c.base;
    for (std::size_t i = 0; i < c.targets.size(); ++i) final_positions[c.targets[i]] = c.values[i];
    glm::dvec3 low(INFINITY), high(-INFINITY);
    for (const auto& p : final_positions) {
      low = glm::min(low, glm::dvec3(glm::vec3(p)));
      high = glm::max(high, glm::dvec3(glm::vec3(p)));
    }
    std::optional<int> base_view;
    if (!c.base.empty()) {
      Bytes data;
      for (const auto& p : c.base) {
        for (int k = 0; k < 3; ++k) put(data, static_cast<float>(p[k]));
      }
      base_view = d.view(data, gl_array_buffer);
    }
    Bytes index_bytes, value_bytes;
    for (std::uint32_t t : c.targets) {
      if (c.index_component == gl_unsigned_byte) put(index_bytes, static_cast<std::uint8_t>(t));
      if (c.index_component == gl_unsigned_short) put(index_bytes, static_cast<std::uint16_t>(t));
      if (c.index_component == gl_unsigned_int) put(index_bytes, t);
    }
    for (const auto& v : c.values) {
      for (int k = 0; k < 3; ++k) put(value_bytes, static_cast<float>(v[k]));
    }
    const int index_view = d.view(index_bytes, std::nullopt), value_view = d.view(value_bytes, std::nullopt);
    json sparse_json = {{"count", c.targets.size()},
                        {"indices", {{"bufferView", index_view}, {"componentType", c.index_component}}},
                        {"values", {{"bufferView", value_view}}}};
    const int position =
        d.accessor(base_view, 0, gl_float, 4, "VEC3", {{"min", vec(low)}, {"max", vec(high)}, {"sparse", sparse_json}});
    json primitive = {{"attributes", {{"POSITION", position}}},
                      {"indices", d.indices({0, 1, 2, 0, 2, 3}, gl_unsigned_short)},
                      {"material", emissive_material(d, c.color)}};
    nodes.push_back(d.add("nodes", {{"mesh", d.add("meshes", {{"primitives", json::array({primitive})}})}}));
    shapes.push_back(polygon(c.label, stage.view, final_positions, c.color));
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "three quads whose POSITION accessors are sparse (u8 indices replacing two vertices, u16 indices over an "
      "accessor without bufferView, u32 indices replacing one vertex): each covers the polygon of its "
      "substituted vertices";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

// ---------------------------------------------------------------------------------------------------------
// Fixtures: primitives

// The seven modes (columns) x non-indexed, u8, u16, u32 indices (rows), one cell of 16 x 16 pixels each.
Fixture primitive_modes(const fs::path& folder) {
  Document d("primitive_modes");
  constexpr int columns = 7, rows = 4, cell_px = 16;
  const double ymag = 1.0, xmag = ymag * columns / rows;
  Stage stage = orthographic_stage(d, xmag, ymag, columns * cell_px, rows * cell_px);
  const double px = 2.0 * ymag / (rows * cell_px);  // world units per pixel
  const glm::dvec3 colors[columns] = {{0.9, 0.2, 0.2}, {0.9, 0.6, 0.1},  {0.8, 0.9, 0.1}, {0.2, 0.9, 0.3},
                                      {0.1, 0.8, 0.9}, {0.3, 0.3, 0.95}, {0.8, 0.3, 0.9}};
  const char* mode_names[columns] = {"POINTS",    "LINES",          "LINE_LOOP",   "LINE_STRIP",
                                     "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN"};
  const int index_types[rows] = {0, gl_unsigned_byte, gl_unsigned_short, gl_unsigned_int};
  const char* index_names[rows] = {"non-indexed", "u8", "u16", "u32"};
  std::vector<int> materials;
  for (const auto& c : colors) materials.push_back(emissive_material(d, c));
  std::vector<int> nodes = {stage.camera_node};
  json shapes = json::array();
  for (int row = 0; row < rows; ++row) {
    for (int column = 0; column < columns; ++column) {
      // Cell-local pixel coordinates (x right, y down from the cell's top-left corner) to world: vertices of
      // points and lines sit on pixel centres, where rasterisation is unambiguous.
      const auto world = [&](double cx, double cy) {
        return glm::dvec3(-xmag + (column * cell_px + cx) * px, ymag - (row * cell_px + cy) * px, 0.0);
      };
      std::vector<glm::dvec3> vertices;
      std::vector<json> expected;
      const std::string label = fmt::format("{} {}", mode_names[column], index_names[row]);
      const glm::dvec3 color = colors[column];
      switch (column) {
        case mode_points:
          vertices = {world(3.5, 3.5), world(11.5, 5.5), world(6.5, 11.5)};
          for (const auto& v : vertices) expected.push_back(point(label, stage.view, v, color));
          break;
        case mode_lines:
          vertices = {world(2.5, 3.5), world(13.5, 3.5), world(3.5, 6.5), world(3.5, 13.5)};
          expected.push_back(segment(label, stage.view, vertices[0], vertices[1], color));
          expected.push_back(segment(label, stage.view, vertices[2], vertices[3], color));
          break;
        case mode_line_loop:
        case mode_line_strip: {
          vertices = {world(3.5, 3.5), world(3.5, 12.5), world(12.5, 12.5), world(12.5, 3.5)};
          const std::size_t segments = column == mode_line_loop ? 4 : 3;
          for (std::size_t i = 0; i < segments; ++i) {
            expected.push_back(segment(label, stage.view, vertices[i], vertices[(i + 1) % 4], color));
          }
          break;
        }
        case mode_triangles:
          vertices = {world(1.5, 14.5), world(14.5, 14.5), world(14.5, 6.5),
                      world(1.5, 14.5), world(14.5, 6.5),  world(3.5, 1.5)};
          expected.push_back(polygon(label, stage.view, {vertices[0], vertices[1], vertices[2], vertices[5]}, color));
          break;
        case mode_triangle_strip:
          // t0, b0, t1, b1, t2: three triangles, the middle one wound the other way in strip order.
          vertices = {world(1.5, 3.5), world(1.5, 13.5), world(8, 1.5), world(8, 14.5), world(14.5, 5.5)};
          expected.push_back(
              polygon(label, stage.view, {vertices[1], vertices[3], vertices[4], vertices[2], vertices[0]}, color));
          break;
        case mode_triangle_fan: {
          const glm::dvec3 centre = world(8, 8);
          vertices = {centre};
          for (int k = 0; k < 5; ++k) {
            const double angle = glm::radians(-20.0 + 60.0 * k);  // 240 degrees of a hexagon, counter-clockwise
            vertices.push_back(world(8 + 6.5 * std::cos(angle), 8 - 6.5 * std::sin(angle)));
          }
          std::vector<glm::dvec3> outline = vertices;
          expected.push_back(polygon(label, stage.view, outline, color));
          break;
        }
      }
      MeshData mesh;
      mesh.mode = column;
      mesh.material = materials[static_cast<std::size_t>(column)];
      if (index_types[row] == 0) {
        mesh.positions = vertices;
      } else {
        // Vertices stored in reverse, the indices putting them back in order: only indices read right draw it.
        mesh.positions.assign(vertices.rbegin(), vertices.rend());
        for (std::size_t i = 0; i < vertices.size(); ++i)
          mesh.indices.push_back(static_cast<std::uint32_t>(vertices.size() - 1 - i));
        mesh.index_component = index_types[row];
      }
      nodes.push_back(d.add("nodes", {{"name", label}, {"mesh", add_mesh(d, mesh)}}));
      for (auto& e : expected) shapes.push_back(std::move(e));
    }
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "a 7 x 4 grid: the seven primitive modes (columns) non-indexed and with u8, u16 and u32 indices (rows; "
      "indexed vertices are stored reversed): points light exactly the pixel at their vertex, lines the pixels "
      "along their segments (a loop closes, a strip does not), triangles, strips and fans cover the outline of "
      "their triangles; nothing else is drawn";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

// ---------------------------------------------------------------------------------------------------------
// Fixtures: nodes

glm::dmat4 trs(glm::dvec3 t, glm::dquat r, glm::dvec3 s) {
  return glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(r) * glm::scale(glm::dmat4(1.0), s);
}

glm::dquat about_z(double degrees) {
  return glm::angleAxis(glm::radians(degrees), glm::dvec3(0, 0, 1));
}

std::vector<glm::dvec3> transformed(const glm::dmat4& m, const std::vector<glm::dvec3>& points) {
  std::vector<glm::dvec3> out;
  for (const auto& p : points) out.emplace_back(m * glm::dvec4(p, 1.0));
  return out;
}

// A right triangle with legs of different lengths: any flip or quarter turn shows.
const std::vector<glm::dvec3> flag = {{0, 0, 0}, {0.5, 0, 0}, {0, 0.3, 0}};

Fixture node_hierarchy(const fs::path& folder) {
  Document d("node_hierarchy");
  Stage stage = orthographic_stage(d);
  MeshData m;
  m.positions = flag;
  const glm::dvec3 colors[] = {{0.9, 0.2, 0.2}, {0.2, 0.9, 0.2}, {0.2, 0.3, 0.95}, {0.9, 0.8, 0.1}};
  std::vector<int> meshes;
  for (const auto& c : colors) {
    m.material = emissive_material(d, c);
    meshes.push_back(add_mesh(d, m));
  }
  // parent (TRS) -> child (matrix) -> grandchild (TRS); another root with a matrix and a TRS child.
  struct Trs {
    glm::dvec3 t;
    glm::dquat r;
    glm::dvec3 s;
    glm::dmat4 matrix() const { return trs(t, r, s); }
    json put(json node) const {
      node["translation"] = vec(t);
      node["rotation"] = quat(r);
      node["scale"] = vec(s);
      return node;
    }
  };
  const Trs parent_trs{{-0.6, -0.7, 0.0}, about_z(30), {1.2, 0.8, 1.0}};
  const Trs grandchild_trs{{0.4, 0.2, 0.1}, about_z(-45), {1.0, 1.0, 1.0}};
  const Trs other_child_trs{{-1.6, 0.2, 0.0}, about_z(180), {1.0, 2.0, 1.0}};
  const glm::dmat4 parent = parent_trs.matrix();
  const glm::dmat4 child_local = glm::translate(glm::dmat4(1.0), {0.7, 0.3, 0.1}) * glm::mat4_cast(about_z(90)) *
                                 glm::scale(glm::dmat4(1.0), {0.6, 1.5, 1.0});
  const glm::dmat4 grandchild_local = grandchild_trs.matrix();
  const glm::dmat4 other_root =
      glm::translate(glm::dmat4(1.0), {0.3, 0.6, 0.3}) * glm::scale(glm::dmat4(1.0), {0.5, 0.5, 1.0});
  const glm::dmat4 other_child_local = other_child_trs.matrix();
  const int grandchild = d.add("nodes", grandchild_trs.put({{"name", "grandchild (TRS)"}, {"mesh", meshes[2]}}));
  const int child = d.add(
      "nodes",
      {{"name", "child (matrix)"}, {"mesh", meshes[1]}, {"matrix", mat(child_local)}, {"children", {grandchild}}});
  const int root =
      d.add("nodes", parent_trs.put({{"name", "parent (TRS)"}, {"mesh", meshes[0]}, {"children", {child}}}));
  const int other_child =
      d.add("nodes", other_child_trs.put({{"name", "child (TRS) of a matrix"}, {"mesh", meshes[3]}}));
  const int other =
      d.add("nodes", {{"name", "root (matrix)"}, {"matrix", mat(other_root)}, {"children", {other_child}}});
  add_scene(d, {stage.camera_node, root, other});
  struct Placed {
    std::string label;
    glm::dmat4 world;
    glm::dvec3 color;
  };
  std::vector<Placed> placed = {{"parent (TRS)", parent, colors[0]},
                                {"child (matrix)", parent * child_local, colors[1]},
                                {"grandchild (TRS)", parent * child_local * grandchild_local, colors[2]},
                                {"TRS child of a matrix root", other_root * other_child_local, colors[3]}};
  std::sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) { return a.world[3].z < b.world[3].z; });
  json shapes = json::array();
  for (const auto& p : placed) shapes.push_back(polygon(p.label, stage.view, transformed(p.world, flag), p.color));
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "one asymmetric triangle placed by four nodes: a TRS parent, its matrix child, that child's TRS child, and "
      "a TRS child of a matrix-only root; each covers the triangle transformed by the product of its ancestors' "
      "local matrices (glTF: T R S), nearer ones over farther ones";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

// Negative-determinant nodes: a front-facing mesh mirrored stays visible, a back-facing one mirrored stays
// culled (glTF: the winding flips with the determinant's sign).
Fixture mirrored_nodes(const fs::path& folder) {
  Document d("mirrored_nodes");
  Stage stage = orthographic_stage(d);
  MeshData front, back;
  front.positions = flag;
  back.positions = {flag[0], flag[2], flag[1]};  // the same triangle wound clockwise: its back faces +Z
  const glm::dvec3 front_color(0.95, 0.6, 0.1), back_color(0.2, 0.9, 0.9);
  front.material = emissive_material(d, front_color);
  back.material = emissive_material(d, back_color);
  const int front_mesh = add_mesh(d, front), back_mesh = add_mesh(d, back);
  struct Case {
    std::string label;
    int mesh;
    glm::dmat4 world;
    bool use_matrix;
    bool visible;
  };
  const glm::dquat none(1, 0, 0, 0);
  const std::vector<Case> cases = {
      {"front-facing", front_mesh, trs({-0.8, 0.3, 0}, none, {1, 1, 1}), false, true},
      {"front-facing, scale -1 in x", front_mesh, trs({0.8, 0.3, 0}, none, {-1, 1, 1}), false, true},
      {"back-facing (culled)", back_mesh, trs({-0.8, -0.7, 0}, none, {1, 1, 1}), false, false},
      {"back-facing, scale -1 in x (culled)", back_mesh, trs({0.8, -0.7, 0}, none, {-1, 1, 1}), false, false},
      {"front-facing, matrix mirroring y", front_mesh, trs({-0.25, 0.8, 0}, none, {1, -1, 1}), true, true},
      {"front-facing, turned 180 degrees (determinant +1)", front_mesh, trs({0.25, -0.1, 0}, about_z(180), {1, 1, 1}),
       false, true},
  };
  std::vector<int> nodes = {stage.camera_node};
  json shapes = json::array();
  for (const Case& c : cases) {
    json node = {{"name", c.label}, {"mesh", c.mesh}};
    if (c.use_matrix) {
      node["matrix"] = mat(c.world);
    } else {
      const glm::dvec3 translation(c.world[3]);
      glm::dvec3 scale = {glm::length(glm::dvec3(c.world[0])), glm::length(glm::dvec3(c.world[1])),
                          glm::length(glm::dvec3(c.world[2]))};
      if (glm::determinant(c.world) < 0) scale.x = -scale.x;
      glm::dmat3 r(c.world);
      r[0] /= scale.x;
      r[1] /= scale.y;
      r[2] /= scale.z;
      const glm::dquat rotation = glm::quat_cast(r);
      node["translation"] = vec(translation);
      if (std::abs(rotation.w) < 1 - 1e-12) node["rotation"] = quat(rotation);
      if (scale != glm::dvec3(1.0)) node["scale"] = vec(scale);
    }
    nodes.push_back(d.add("nodes", node));
    const glm::dvec3 color = c.mesh == front_mesh ? front_color : back_color;
    if (c.visible) {
      shapes.push_back(polygon(c.label, stage.view, transformed(c.world, flag), color));
    } else {
      shapes.push_back(
          polygon(c.label, stage.view, transformed(c.world, flag), background_color, {"back_face_culling"}));
    }
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "single-sided triangles under nodes with negative determinants (scale -1 in x; a matrix mirroring y): "
      "front-facing ones stay visible, mirrored where the node mirrors them; back-facing ones stay culled "
      "whatever the determinant";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

Fixture double_sided(const fs::path& folder) {
  Document d("double_sided");
  Stage stage = orthographic_stage(d);
  struct Case {
    std::string label;
    bool facing_camera;
    bool double_sided;
    glm::dvec3 base;
    glm::dvec2 low, high;
  };
  const std::vector<Case> cases = {
      {"front face, single-sided", true, false, {0.7, 0.3, 0.2}, {-0.9, 0.1}, {-0.1, 0.9}},
      {"back face, single-sided (culled)", false, false, {0.9, 0.9, 0.2}, {0.1, 0.1}, {0.9, 0.9}},
      {"back face, double-sided (lit with the normal flipped)",
       false,
       true,
       {0.2, 0.5, 0.8},
       {-0.9, -0.9},
       {-0.1, -0.1}},
      {"front face, double-sided", true, true, {0.4, 0.8, 0.3}, {0.1, -0.9}, {0.9, -0.1}},
  };
  std::vector<int> nodes = {stage.camera_node, add_frontal_light(d)};
  json shapes = json::array();
  for (const Case& c : cases) {
    Quad q = rect(c.low, c.high);
    if (!c.facing_camera) q = {q.origin + q.s, -q.s, q.t};  // wound clockwise as seen: the normal is -Z
    const int material = lit_material(d, {c.base, 1.0}, std::nullopt, {{"doubleSided", c.double_sided}});
    nodes.push_back(d.add("nodes", {{"name", c.label}, {"mesh", add_mesh(d, quad_mesh(q, material))}}));
    if (!c.facing_camera && !c.double_sided) {
      shapes.push_back(polygon(c.label, stage.view, q.corners(), background_color, {"back_face_culling"}));
    } else if (!c.facing_camera) {
      shapes.push_back(polygon(c.label, stage.view, q.corners(), c.base * frontal_light,
                               {"back_face_culling", "back_face_normal_flip"}));
    } else {
      shapes.push_back(polygon(c.label, stage.view, q.corners(), c.base * frontal_light));
    }
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "four quads lit head-on, two facing the camera and two facing away (normal -Z, wound clockwise as seen): "
      "the single-sided back face is culled; the double-sided back face is lit with its normal flipped (glTF), "
      "so it shows its full base colour; front faces show theirs";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

// ---------------------------------------------------------------------------------------------------------
// Fixtures: scenes and cameras

Fixture scenes(const fs::path& folder) {
  Document d("scenes");
  Stage stage = orthographic_stage(d);
  const glm::dvec3 red(0.9, 0.2, 0.2), green(0.2, 0.9, 0.3), blue(0.2, 0.3, 0.9);
  const Quad only0 = rect({-0.8, 0.1}, {-0.1, 0.8}), shared = rect({-0.4, -0.8}, {0.4, -0.3});
  const std::vector<glm::dvec3> only1 = {{0.1, 0.1, 0}, {0.8, 0.1, 0}, {0.1, 0.8, 0}};
  const int node0 =
      d.add("nodes", {{"name", "in scene 0"}, {"mesh", add_mesh(d, quad_mesh(only0, emissive_material(d, red)))}});
  MeshData tri;
  tri.positions = only1;
  tri.material = emissive_material(d, green);
  const int node1 = d.add("nodes", {{"name", "in scene 1"}, {"mesh", add_mesh(d, tri)}});
  const int both =
      d.add("nodes", {{"name", "in both"}, {"mesh", add_mesh(d, quad_mesh(shared, emissive_material(d, blue)))}});
  d.add("scenes", {{"name", "zero"}, {"nodes", {stage.camera_node, node0, both}}});
  d.add("scenes", {{"name", "one"}, {"nodes", {stage.camera_node, node1, both}}});
  d.doc["scene"] = 1;
  const json scene0 = {polygon("quad of scene 0", stage.view, only0.corners(), red),
                       polygon("quad of both scenes", stage.view, shared.corners(), blue)};
  const json scene1 = {polygon("triangle of scene 1", stage.view, only1, green),
                       polygon("quad of both scenes", stage.view, shared.corners(), blue)};
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "two scenes sharing the camera and one quad, `scene` = 1: the default render and --scene 1 show scene 1's "
      "triangle and the shared quad only, --scene 0 scene 0's quad and the shared quad only";
  f.renders.push_back(render_case("default scene (1)", stage.view, scene1));
  f.renders.push_back(render_case("--scene 0", stage.view, scene0, {{"scene", 0}}));
  f.renders.push_back(render_case("--scene 1", stage.view, scene1, {{"scene", 1}}));
  return f;
}

// Three cameras, each seeing one triangle face-on and the other two exactly edge-on (their planes pass
// through its eye).
Fixture cameras(const fs::path& folder) {
  Document d("cameras");
  constexpr int size = 64;
  const double s45 = std::sqrt(0.5);
  struct Cam {
    std::string name;
    json camera;
    glm::dvec3 position;
    glm::dquat rotation;
    std::function<View(const glm::dmat4&)> view;
  };
  const std::vector<Cam> cams = {
      {"front",
       {{"type", "perspective"},
        {"perspective", {{"yfov", 0.7}, {"aspectRatio", 1.0}, {"znear", 0.1}, {"zfar", 50.0}}}},
       {0, 0, 3},
       glm::dquat(1, 0, 0, 0),
       [](const glm::dmat4& w) { return perspective_view(w, 0.7, 0.1, 50.0, size, size); }},
      {"side",
       {{"type", "orthographic"}, {"orthographic", {{"xmag", 1.0}, {"ymag", 1.0}, {"znear", 0.5}, {"zfar", 20.0}}}},
       {4, 0, 0},
       glm::dquat(s45, 0, s45, 0),
       [](const glm::dmat4& w) { return orthographic_view(w, 1.0, 1.0, 0.5, 20.0, size, size); }},
      {"top",
       {{"type", "perspective"}, {"perspective", {{"yfov", 0.9}, {"aspectRatio", 1.0}, {"znear", 0.1}}}},
       {0, 3, 0},
       glm::dquat(s45, -s45, 0, 0),
       [](const glm::dmat4& w) { return perspective_view(w, 0.9, 0.1, 1e4, size, size); }},
  };
  std::vector<int> nodes;
  std::vector<View> views;
  for (const Cam& c : cams) {
    json camera = c.camera;
    camera["name"] = c.name;
    const int index = d.add("cameras", camera);
    nodes.push_back(d.add("nodes", {{"name", c.name + " camera"},
                                    {"camera", index},
                                    {"translation", vec(c.position)},
                                    {"rotation", quat(c.rotation)}}));
    views.push_back(c.view(trs(c.position, c.rotation, glm::dvec3(1.0))));
  }
  const std::vector<std::vector<glm::dvec3>> triangles_world = {
      {{0.2, 0.1, 0}, {0.8, 0.1, 0}, {0.2, 0.5, 0}},        // z = 0, faces +Z (front)
      {{0, 0.1, -0.2}, {0, 0.1, -0.8}, {0, 0.6, -0.2}},     // x = 0, faces +X (side)
      {{-0.7, 0, -0.2}, {-0.2, 0, -0.2}, {-0.7, 0, -0.6}},  // y = 0, faces +Y (top)
  };
  const glm::dvec3 colors[] = {{0.9, 0.2, 0.2}, {0.2, 0.9, 0.3}, {0.2, 0.3, 0.95}};
  for (int i = 0; i < 3; ++i) {
    MeshData m;
    m.positions = triangles_world[i];
    m.material = emissive_material(d, colors[i]);
    nodes.push_back(d.add("nodes", {{"mesh", add_mesh(d, m)}}));
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "three cameras on nodes (perspective 'front' on +Z, orthographic 'side' on +X turned 90 degrees about Y, "
      "infinite perspective 'top' on +Y turned -90 degrees about X) and three triangles, each in a plane through "
      "the other two cameras' eyes: each camera shows its own triangle where its projection puts it and "
      "nothing else; the default is camera 0";
  const char* labels[] = {"default (camera 0)", "--camera side", "--camera 2"};
  const json options[] = {json::object(), {{"camera", "side"}}, {{"camera", "2"}}};
  for (int i = 0; i < 3; ++i) {
    f.renders.push_back(render_case(
        labels[i], views[i],
        {polygon(fmt::format("triangle facing the {} camera", cams[i].name), views[i], triangles_world[i], colors[i])},
        options[i]));
  }
  return f;
}

// ---------------------------------------------------------------------------------------------------------
// Fixtures: materials

Fixture base_color(const fs::path& folder) {
  Document d("base_color");
  Stage stage = orthographic_stage(d);
  const Picture picture = random_picture(4, 4, 23);
  const int texture = d.texture(d.image(picture, ImageStore::file));
  const glm::dvec3 vertex_color(0.9, 0.4, 0.6);
  struct Case {
    std::string label;
    glm::dvec3 factor;
    bool textured, colored;
    glm::dvec2 low;
  };
  const std::vector<Case> cases = {
      {"baseColorFactor", {0.8, 0.5, 0.3}, false, false, {-0.9, 0.1}},
      {"baseColorFactor x baseColorTexture", {0.9, 0.8, 1.0}, true, false, {0.1, 0.1}},
      {"baseColorFactor x COLOR_0", {0.6, 0.9, 0.7}, false, true, {-0.9, -0.9}},
      {"baseColorFactor x baseColorTexture x COLOR_0", {1.0, 0.9, 0.8}, true, true, {0.1, -0.9}},
  };
  std::vector<int> nodes = {stage.camera_node, add_frontal_light(d)};
  json shapes = json::array();
  for (const Case& c : cases) {
    const Quad q = rect(c.low, c.low + glm::dvec2(0.8));
    MeshData m = quad_mesh(q, lit_material(d, {c.factor, 1.0}, c.textured ? std::optional<int>(texture) : std::nullopt),
                           c.textured);
    if (c.colored) m.colors.assign(4, vertex_color);
    nodes.push_back(d.add("nodes", {{"name", c.label}, {"mesh", add_mesh(d, m)}}));
    const glm::dvec3 tint = c.factor * (c.colored ? vertex_color : glm::dvec3(1.0)) * frontal_light;
    std::vector<std::string> needs;
    if (c.textured) needs.push_back("gltf_image_orientation");
    if (c.colored) needs.push_back("vertex_colors");
    if (c.textured) {
      const UvMap uv;
      shapes.push_back(surface(
          c.label, stage.view, q,
          [&, tint, uv](double a, double b) -> std::optional<glm::dvec3> {
            return glm::dvec3(*sample_magnified(picture, SamplerModel{}, uv.at(a, b))) * tint;
          },
          needs));
    } else {
      shapes.push_back(polygon(c.label, stage.view, q.corners(), tint, needs));
    }
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "four quads lit head-on by a white light: baseColorFactor alone, x a 4x4 baseColorTexture (bilinear, "
      "sRGB-decoded), x COLOR_0, and all three: each pixel is their product";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

Fixture emissive(const fs::path& folder) {
  Document d("emissive");
  Stage stage = orthographic_stage(d);
  d.use_extension("KHR_materials_emissive_strength");
  const Picture picture = random_picture(4, 4, 31);
  const int texture = d.texture(d.image(picture, ImageStore::file));
  struct Case {
    std::string label;
    glm::dvec3 factor;
    double strength;  // 0: no KHR_materials_emissive_strength
    bool textured;
    glm::dvec2 low;
  };
  const std::vector<Case> cases = {
      {"emissiveFactor", {0.7, 0.35, 0.1}, 0, false, {-0.9, 0.1}},
      {"emissiveFactor x emissiveTexture", {1.0, 0.9, 0.8}, 0, true, {0.1, 0.1}},
      {"emissiveFactor x KHR_materials_emissive_strength 4", {0.1, 0.2, 0.05}, 4, false, {-0.9, -0.9}},
      {"emissiveFactor x emissiveTexture x strength 2", {0.5, 0.45, 0.4}, 2, true, {0.1, -0.9}},
  };
  std::vector<int> nodes = {stage.camera_node};
  json shapes = json::array();
  for (const Case& c : cases) {
    const Quad q = rect(c.low, c.low + glm::dvec2(0.8));
    json extra = json::object();
    if (c.textured) extra["emissiveTexture"] = {{"index", texture}};
    if (c.strength > 0) extra["extensions"] = {{"KHR_materials_emissive_strength", {{"emissiveStrength", c.strength}}}};
    const int material = emissive_material(d, c.factor, extra);
    nodes.push_back(d.add("nodes", {{"name", c.label}, {"mesh", add_mesh(d, quad_mesh(q, material, c.textured))}}));
    const glm::dvec3 emitted = c.factor * (c.strength > 0 ? c.strength : 1.0);
    if (c.textured) {
      const UvMap uv;
      shapes.push_back(surface(c.label, stage.view, q,
                               [&, emitted, uv](double a, double b) -> std::optional<glm::dvec3> {
                                 return glm::dvec3(*sample_magnified(picture, SamplerModel{}, uv.at(a, b))) * emitted;
                               },
                               {"gltf_image_orientation", "emissive_texture"}));
    } else {
      shapes.push_back(polygon(c.label, stage.view, q.corners(), emitted));
    }
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "four quads with black base colour (so only emission shows): emissiveFactor, x a 4x4 emissiveTexture "
      "(sRGB-decoded, bilinear), x KHR_materials_emissive_strength, and both: each pixel is their product";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

Fixture alpha_modes(const fs::path& folder) {
  Document d("alpha_modes");
  Stage stage = orthographic_stage(d, 1.5, 1.0, 96, 64);
  const glm::dvec3 backdrop_color(0.1, 0.2, 0.6);
  const Quad backdrop = rect({-1.45, -0.95}, {1.45, 0.95}, -0.5);
  std::vector<int> nodes = {
      stage.camera_node, add_frontal_light(d),
      d.add("nodes",
            {{"name", "backdrop"}, {"mesh", add_mesh(d, quad_mesh(backdrop, emissive_material(d, backdrop_color)))}})};
  json shapes = {polygon("opaque backdrop", stage.view, backdrop.corners(), backdrop_color)};
  Picture alpha_picture = random_picture(4, 4, 41);
  const std::uint8_t column_alpha[4] = {0, 255, 60, 200};
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) alpha_picture.rgba[static_cast<std::size_t>(y * 4 + x) * 4 + 3] = column_alpha[x];
  }
  const int alpha_texture = d.texture(d.image(alpha_picture, ImageStore::file));
  struct Case {
    std::string label;
    const char* mode;
    std::optional<double> cutoff;
    glm::dvec4 base;
    bool textured;
  };
  const std::vector<Case> cases = {
      {"OPAQUE, alpha 0.3 ignored", "OPAQUE", std::nullopt, {0.8, 0.6, 0.1, 0.3}, false},
      {"MASK, alpha 0.6 over the default cutoff 0.5", "MASK", std::nullopt, {0.2, 0.8, 0.3, 0.6}, false},
      {"MASK, alpha 0.4 under the default cutoff 0.5", "MASK", std::nullopt, {0.9, 0.3, 0.7, 0.4}, false},
      {"MASK, alpha 0.7 under cutoff 0.8", "MASK", 0.8, {0.9, 0.9, 0.2, 0.7}, false},
      {"BLEND, alpha 0.5", "BLEND", std::nullopt, {0.9, 0.9, 0.9, 0.5}, false},
      {"MASK on the texture's alpha (columns 0, 1, 0.24, 0.78)", "MASK", std::nullopt, {1, 1, 1, 1}, true},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const double x0 = -1.5 + static_cast<double>(i % 3) * 1.0, y0 = i < 3 ? 0.0 : -1.0;
    const Quad q = rect({x0 + 0.15, y0 + 0.15}, {x0 + 0.85, y0 + 0.85});
    json extra = {{"alphaMode", c.mode}};
    if (c.cutoff) extra["alphaCutoff"] = *c.cutoff;
    const int material = lit_material(d, c.base, c.textured ? std::optional<int>(alpha_texture) : std::nullopt, extra);
    nodes.push_back(d.add("nodes", {{"name", c.label}, {"mesh", add_mesh(d, quad_mesh(q, material, c.textured))}}));
    const glm::dvec3 lit = glm::dvec3(c.base) * frontal_light;
    const double cutoff = c.cutoff.value_or(0.5);
    const std::string mode = c.mode;
    if (c.textured) {
      const UvMap uv;
      shapes.push_back(surface(c.label, stage.view, q,
                               [&, uv, cutoff, lit](double a, double b) -> std::optional<glm::dvec3> {
                                 const glm::dvec4 t = *sample_magnified(alpha_picture, SamplerModel{}, uv.at(a, b));
                                 if (std::abs(t.w - cutoff) < 0.05)
                                   return std::nullopt;  // where bilinear alpha crosses the cutoff
                                 return t.w >= cutoff ? glm::dvec3(t) * lit : backdrop_color;
                               },
                               {"alpha_modes", "gltf_image_orientation"}));
    } else if (mode == "OPAQUE" || (mode == "MASK" && c.base.w >= cutoff)) {
      shapes.push_back(polygon(c.label, stage.view, q.corners(), lit));
    } else if (mode == "MASK") {
      shapes.push_back(polygon(c.label, stage.view, q.corners(), backdrop_color, {"alpha_modes"}));
    } else {
      shapes.push_back(
          polygon(c.label, stage.view, q.corners(), c.base.w * lit + (1 - c.base.w) * backdrop_color, {"alpha_modes"}));
    }
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "six quads lit head-on in front of an opaque emissive backdrop: OPAQUE ignores alpha; MASK shows the base "
      "colour where alpha >= alphaCutoff (default 0.5, or 0.8) and the backdrop elsewhere, also per texel of a "
      "texture's alpha; BLEND composites alpha x colour + (1 - alpha) x backdrop in linear light";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

Fixture samplers(const fs::path& folder) {
  Document d("samplers");
  Stage stage = orthographic_stage(d, 1.5, 1.0, 96, 64);
  const Picture small = random_picture(2, 2, 53), fine = random_picture(64, 64, 59), checker = checker_picture(64);
  const int small_image = d.image(small, ImageStore::file), fine_image = d.image(fine, ImageStore::file),
            checker_image = d.image(checker, ImageStore::file);
  struct Case {
    std::string label;
    int image;
    const Picture* picture;
    SamplerModel sampler;
    bool explicit_sampler;
    UvMap uv;
    glm::dvec2 low, high;
    bool mipmapped_mean;  // expectation: the linear mean of the picture (minified through mipmaps)
  };
  const UvMap three_repeats{{-1.0, 2.0}, {3.0, 0.0}, {0.0, -3.0}};
  const double cell = 2.0 / 64.0;  // world units per pixel
  // Minified 4:1 with pixel centres on texel centres: UVs shifted by half a texel.
  const double half_texel = 0.5 / 64.0;
  const UvMap minified{{half_texel, 1.0 + half_texel}, {1.0, 0.0}, {0.0, -1.0}};
  const std::vector<Case> cases = {
      {"wrap REPEAT x REPEAT, UV -1..2",
       small_image,
       &small,
       {gl_nearest, gl_nearest, gl_repeat, gl_repeat},
       true,
       three_repeats,
       {-1.4, 0.1},
       {-0.75, 0.75},
       false},
      {"wrap CLAMP_TO_EDGE x CLAMP_TO_EDGE, UV -1..2",
       small_image,
       &small,
       {gl_nearest, gl_nearest, gl_clamp_to_edge, gl_clamp_to_edge},
       true,
       three_repeats,
       {-0.65, 0.1},
       {0.0, 0.75},
       false},
      {"wrap MIRRORED_REPEAT x MIRRORED_REPEAT, UV -1..2",
       small_image,
       &small,
       {gl_nearest, gl_nearest, gl_mirrored_repeat, gl_mirrored_repeat},
       true,
       three_repeats,
       {0.1, 0.1},
       {0.75, 0.75},
       false},
      {"wrap MIRRORED_REPEAT x CLAMP_TO_EDGE, UV -1..2",
       small_image,
       &small,
       {gl_nearest, gl_nearest, gl_mirrored_repeat, gl_clamp_to_edge},
       true,
       three_repeats,
       {0.85, 0.1},
       {1.5, 0.75},
       false},
      {"magFilter NEAREST",
       small_image,
       &small,
       {gl_nearest, gl_nearest, gl_clamp_to_edge, gl_clamp_to_edge},
       true,
       UvMap{},
       {-1.4, -0.9},
       {-0.75, -0.25},
       false},
      {"magFilter LINEAR",
       small_image,
       &small,
       {gl_linear, gl_linear, gl_clamp_to_edge, gl_clamp_to_edge},
       true,
       UvMap{},
       {-0.65, -0.9},
       {0.0, -0.25},
       false},
      {"minFilter NEAREST (4:1, no mipmaps)",
       fine_image,
       &fine,
       {gl_nearest, gl_nearest, gl_repeat, gl_repeat},
       true,
       minified,
       {0.1, -0.9},
       {0.1 + 16 * cell, -0.9 + 16 * cell},
       false},
      {"default sampler (trilinear) on a 1-texel checker, 4:1",
       checker_image,
       &checker,
       {},
       false,
       minified,
       {0.85, -0.9},
       {0.85 + 16 * cell, -0.9 + 16 * cell},
       true},
  };
  std::vector<int> nodes = {stage.camera_node, add_frontal_light(d)};
  json shapes = json::array();
  for (const Case& c : cases) {
    const Quad q = rect(c.low, c.high);
    const int texture = d.texture(c.image, c.explicit_sampler ? std::optional<SamplerModel>(c.sampler) : std::nullopt);
    nodes.push_back(d.add(
        "nodes",
        {{"name", c.label}, {"mesh", add_mesh(d, quad_mesh(q, lit_material(d, {1, 1, 1, 1}, texture), true, c.uv))}}));
    // The mean of a minified checker is the same whichever way up the picture is.
    std::vector<std::string> needs;
    if (!c.mipmapped_mean) needs.push_back("gltf_image_orientation");
    if (c.explicit_sampler) needs.push_back("samplers");
    const Picture& picture = *c.picture;
    glm::dvec3 mean(0.0);
    for (int y = 0; y < picture.height; ++y) {
      for (int x = 0; x < picture.width; ++x) mean += glm::dvec3(texel(picture, x, y));
    }
    mean /= static_cast<double>(picture.width * picture.height);
    const bool minifying = &picture == &fine;
    const SamplerModel sampler = c.sampler;
    const UvMap uv = c.uv;
    const bool mean_only = c.mipmapped_mean;
    shapes.push_back(surface(
        c.label, stage.view, q,
        [&picture, sampler, uv, mean, mean_only, minifying](double a, double b) -> std::optional<glm::dvec3> {
          if (mean_only) return mean * frontal_light;
          const auto t = sample(picture, sampler, uv.at(a, b), minifying ? sampler.min : sampler.mag);
          if (!t) return std::nullopt;
          return glm::dvec3(*t) * frontal_light;
        },
        needs));
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "textured quads lit head-on. Top row: a 2x2 texture over UV -1..2, NEAREST, in four wrap combinations: each "
      "pixel is the texel its wrapped UV selects. Bottom row: the 2x2 texture magnified NEAREST (blocks) and "
      "LINEAR (the bilinear mix of sRGB-decoded texels); a 64x64 texture minified 4:1 with NEAREST (exactly the "
      "texel at the pixel centre); a 64x64 1-texel checker minified 4:1 through the default trilinear mipmaps "
      "(its linear mean)";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

Fixture texture_transform(const fs::path& folder) {
  Document d("texture_transform");
  Stage stage = orthographic_stage(d);
  d.use_extension("KHR_texture_transform");
  const Picture picture = random_picture(4, 4, 67);
  const int texture = d.texture(d.image(picture, ImageStore::file));
  struct Case {
    std::string label;
    glm::dvec2 offset;
    double rotation;
    glm::dvec2 scale;
    bool second_set;
    glm::dvec2 low;
  };
  const std::vector<Case> cases = {
      {"offset (0.5, 0.25)", {0.5, 0.25}, 0.0, {1, 1}, false, {-0.9, 0.1}},
      {"rotation 0.5 rad", {0, 0}, 0.5, {1, 1}, false, {0.1, 0.1}},
      {"offset, rotation and anisotropic scale", {0.3, -0.2}, -0.7, {1.5, 0.75}, false, {-0.9, -0.9}},
      {"scale 2 with texCoord 1 (TEXCOORD_1)", {0, 0}, 0.0, {2, 2}, true, {0.1, -0.9}},
  };
  std::vector<int> nodes = {stage.camera_node, add_frontal_light(d)};
  json shapes = json::array();
  const UvMap uv0, uv1{{0.25, 0.75}, {0.5, 0.0}, {0.0, -0.5}};
  for (const Case& c : cases) {
    const Quad q = rect(c.low, c.low + glm::dvec2(0.8));
    json transform = {{"offset", vec(c.offset)}, {"rotation", c.rotation}, {"scale", vec(c.scale)}};
    if (c.second_set) transform["texCoord"] = 1;
    json material = {{"pbrMetallicRoughness", pbr({1, 1, 1, 1}, texture)}};
    material["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {{"KHR_texture_transform", transform}};
    const int m = d.add("materials", material);
    MeshData mesh = quad_mesh(q, m, true, uv0);
    if (c.second_set) mesh.uvs1 = uv1.corners();
    nodes.push_back(d.add("nodes", {{"name", c.label}, {"mesh", add_mesh(d, mesh)}}));
    const UvMap used = c.second_set ? uv1 : uv0;
    std::vector<std::string> needs = {"gltf_image_orientation", "texture_transform"};
    if (c.second_set) needs.push_back("second_uv_set");
    shapes.push_back(surface(
        c.label, stage.view, q,
        [&, c, used](double a, double b) -> std::optional<glm::dvec3> {
          const glm::dvec2 uv = texture_transform(used.at(a, b), c.offset, c.rotation, c.scale);
          return glm::dvec3(*sample_magnified(picture, SamplerModel{}, uv)) * frontal_light;
        },
        needs));
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "four quads with a 4x4 base colour texture under KHR_texture_transform (offset; rotation; offset, rotation "
      "and anisotropic scale; scale with texCoord 1 reading TEXCOORD_1): each pixel is the bilinear sample at "
      "T R S x UV (rotation counter-clockwise in glTF's V-down UV space)";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

// ---------------------------------------------------------------------------------------------------------
// Fixtures: lights

Fixture lights_directional(const fs::path& folder) {
  Document d("lights_directional");
  Stage stage = orthographic_stage(d);
  const glm::dvec3 light_color(1.0, 0.8, 0.6);
  const double intensity = 1.2, tilt_deg = 60.0;
  const glm::dquat rotation = glm::angleAxis(glm::radians(tilt_deg), glm::dvec3(1, 0, 0));
  const int light = add_light(d, {{"type", "directional"}, {"color", vec(light_color)}, {"intensity", intensity}});
  const int light_node = d.add(
      "nodes",
      {{"name", "light"}, {"rotation", quat(rotation)}, {"extensions", {{"KHR_lights_punctual", {{"light", light}}}}}});
  const glm::dvec3 travel = glm::dvec3(glm::mat4_cast(rotation) * glm::dvec4(0, 0, -1, 0));
  const glm::dvec3 base(0.7, 0.8, 0.9);
  const int material = lit_material(d, {base, 1.0});
  struct Case {
    std::string label;
    glm::dvec3 normal;
    glm::dvec2 low;
  };
  const std::vector<Case> cases = {
      {"normal +Z", {0, 0, 1}, {-0.9, -0.4}},
      {"normal tilted towards the light", glm::normalize(glm::dvec3(0, -0.5, 1)), {-0.1, 0.1}},
      {"normal facing away from the light", glm::normalize(glm::dvec3(0, 1, 0.2)), {-0.1, -0.9}},
  };
  std::vector<int> nodes = {stage.camera_node, light_node};
  json shapes = json::array();
  for (const Case& c : cases) {
    const Quad q = rect(c.low, c.low + glm::dvec2(0.8));
    MeshData m = quad_mesh(q, material);
    m.normals.assign(4, c.normal);
    nodes.push_back(d.add("nodes", {{"name", c.label}, {"mesh", add_mesh(d, m)}}));
    const double cosine = std::max(0.0, glm::dot(c.normal, -travel));
    shapes.push_back(polygon(fmt::format("{} (N.L = {:.3f})", c.label, cosine), stage.view, q.corners(),
                             base * light_color * intensity * cosine));
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "a KHR_lights_punctual directional light (colour x intensity 1.2) on a node turned 60 degrees about X, so it "
      "travels along that node's -Z; three quads with different normals: each shows base x light x max(0, N.L)";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

// A point or spot light above a plane: each pixel is base x I x cos / d^2 (glTF's inverse-square law;
// glint softens it within 1 mm, far below these distances).
Fixture lights_positional(const fs::path& folder, bool spot) {
  Document d(spot ? "lights_spot" : "lights_point");
  Stage stage = orthographic_stage(d);
  const glm::dvec3 light_color(1.0, 0.9, 0.7), base(0.8, 0.85, 0.9);
  const double intensity = spot ? 0.6 : 0.3, outer = glm::radians(35.0), inner = glm::radians(30.0);
  const glm::dvec3 position = spot ? glm::dvec3(-0.1, 0.15, 0.9) : glm::dvec3(0.3, -0.2, 0.6);
  // The spot points down -Z tilted 10 degrees about X; glTF lights shine along their node's -Z.
  const glm::dquat rotation = spot ? glm::angleAxis(glm::radians(10.0), glm::dvec3(1, 0, 0)) : glm::dquat(1, 0, 0, 0);
  const glm::dvec3 axis = glm::dvec3(glm::mat4_cast(rotation) * glm::dvec4(0, 0, -1, 0));
  json light = {{"type", spot ? "spot" : "point"}, {"color", vec(light_color)}, {"intensity", intensity}};
  if (spot) light["spot"] = {{"innerConeAngle", inner}, {"outerConeAngle", outer}};
  const int light_index = add_light(d, light);
  json light_node = {{"name", "light"},
                     {"translation", vec(position)},
                     {"extensions", {{"KHR_lights_punctual", {{"light", light_index}}}}}};
  if (spot) light_node["rotation"] = quat(rotation);
  const Quad plane = rect({-0.95, -0.95}, {0.95, 0.95});
  add_scene(
      d, {stage.camera_node, d.add("nodes", light_node),
          d.add("nodes", {{"name", "plane"}, {"mesh", add_mesh(d, quad_mesh(plane, lit_material(d, {base, 1.0})))}})});
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      spot ? "a KHR_lights_punctual spot light (inner 30, outer 35 degrees, tilted 10 degrees) above a plane: inside "
             "the inner cone each pixel is base x colour x intensity x cos(theta) / d^2, outside the "
             "outer cone it is black; the band between (glTF's smooth falloff) is not checked"
           : "a KHR_lights_punctual point light above a plane: each pixel is base x colour x intensity x "
             "cos(theta) / d^2 at the point of the plane the pixel centre sees";
  f.renders.push_back(render_case("default", stage.view,
                                  {surface(spot ? "plane under a spot light" : "plane under a point light", stage.view,
                                           plane, [&](double a, double b) -> std::optional<glm::dvec3> {
                                             const glm::dvec3 p = plane.at(a, b), to_light = position - p;
                                             const double distance = glm::length(to_light);
                                             const double cosine = std::max(0.0, to_light.z / distance);
                                             if (spot) {
                                               const double angle = std::acos(
                                                   std::clamp(glm::dot(-to_light / distance, axis), -1.0, 1.0));
                                               if (angle > outer + 0.01) return glm::dvec3(0.0);
                                               if (angle > inner - 0.01) return std::nullopt;
                                             }
                                             return base * light_color * intensity * cosine / (distance * distance);
                                           })}));
  return f;
}

// ---------------------------------------------------------------------------------------------------------
// Fixtures: deformation and animation

Fixture morph_targets(const fs::path& folder) {
  Document d("morph_targets");
  Stage stage = orthographic_stage(d);
  const std::vector<glm::dvec3> base = {{0, 0, 0}, {0.4, 0, 0}, {0.4, 0.4, 0}, {0, 0.4, 0}};
  const std::vector<glm::dvec3> delta1 = {{0, 0, 0}, {0, 0, 0}, {0, 0.35, 0}, {0, 0, 0}};  // raises the top right
  const std::vector<glm::dvec3> delta2 = {{0, 0, 0}, {0.35, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // pulls the bottom right out
  json primitive = {
      {"attributes", {{"POSITION", d.floats(base, "VEC3")}}},
      {"targets", json::array({{{"POSITION", d.floats(delta1, "VEC3")}}, {{"POSITION", d.floats(delta2, "VEC3")}}})},
      {"indices", d.indices({0, 1, 2, 0, 2, 3}, gl_unsigned_short)},
      {"material", emissive_material(d, {0.9, 0.5, 0.2}, two_sided)}};
  const std::vector<double> default_weights = {0.5, 0.25};
  const int mesh = d.add("meshes", {{"primitives", json::array({primitive})}, {"weights", default_weights}});
  struct Case {
    std::string label;
    std::optional<std::vector<double>> node_weights;
    glm::dvec3 translation;
    glm::dvec3 color;
  };
  const std::vector<Case> cases = {
      {"mesh default weights (0.5, 0.25)", std::nullopt, {-0.9, 0.1, 0}, {0.9, 0.5, 0.2}},
      {"node weights (1, 0)", std::vector<double>{1.0, 0.0}, {0.1, 0.1, 0}, {0.9, 0.5, 0.2}},
      {"node weights (0, 0): the base shape", std::vector<double>{0.0, 0.0}, {-0.9, -0.9, 0}, {0.9, 0.5, 0.2}},
      {"node weights (0.2, 1)", std::vector<double>{0.2, 1.0}, {0.1, -0.9, 0}, {0.9, 0.5, 0.2}},
  };
  std::vector<int> nodes = {stage.camera_node};
  json shapes = json::array();
  for (const Case& c : cases) {
    json node = {{"name", c.label}, {"mesh", mesh}, {"translation", vec(c.translation)}};
    if (c.node_weights) node["weights"] = *c.node_weights;
    nodes.push_back(d.add("nodes", node));
    const std::vector<double>& w = c.node_weights ? *c.node_weights : default_weights;
    std::vector<glm::dvec3> morphed;
    for (std::size_t i = 0; i < base.size(); ++i)
      morphed.push_back(base[i] + w[0] * delta1[i] + w[1] * delta2[i] + c.translation);
    shapes.push_back(triangles(c.label, stage.view, morphed, {0, 1, 2, 0, 2, 3}, c.color));
  }
  add_scene(d, nodes);
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "one square with two POSITION morph targets and mesh weights (0.5, 0.25), placed by four nodes (the mesh's "
      "default weights, and node weights (1, 0), (0, 0), (0.2, 1)): each covers base + sum of weight x target";
  f.renders.push_back(render_case("default", stage.view, shapes));
  return f;
}

Fixture skins(const fs::path& folder) {
  Document d("skins");
  Stage stage = orthographic_stage(d);
  // A vertical strip of two quads: the bottom four vertices follow joint 0, the top two joint 1.
  const double w = 0.15;
  const std::vector<glm::dvec3> bind = {{-w, 0, 0}, {w, 0, 0}, {-w, 0.5, 0}, {w, 0.5, 0}, {-w, 1.0, 0}, {w, 1.0, 0}};
  const std::vector<std::uint32_t> indices = {0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4};
  const std::vector<int> vertex_joint = {0, 0, 0, 0, 1, 1};
  // Bind pose: joint 0 at the origin, joint 1 at (0, 0.5). Pose: joint 0 moved, joint 1 bent 60 degrees.
  const glm::dmat4 bind0 = glm::dmat4(1.0), bind1 = glm::translate(glm::dmat4(1.0), {0, 0.5, 0});
  const glm::dvec3 joint0_translation(-0.3, -0.7, 0);
  const glm::dquat joint1_rotation = about_z(60);
  const glm::dmat4 joint0_world = glm::translate(glm::dmat4(1.0), joint0_translation);
  const glm::dmat4 joint1_world = joint0_world * trs({0, 0.5, 0}, joint1_rotation, glm::dvec3(1.0));
  const glm::dmat4 inverse_bind[2] = {glm::inverse(bind0), glm::inverse(bind1)};
  const glm::dmat4 joint_matrix[2] = {joint0_world * inverse_bind[0], joint1_world * inverse_bind[1]};
  std::vector<std::vector<double>> joints, weights;
  for (int j : vertex_joint) {
    joints.push_back({static_cast<double>(j), 0, 0, 0});
    weights.push_back({1.0, 0.0, 0.0, 0.0});
  }
  Bytes joint_bytes;
  for (const auto& j : joints) {
    for (double v : j) put(joint_bytes, static_cast<std::uint8_t>(v));
  }
  const int joints_accessor =
      d.accessor(d.view(joint_bytes, gl_array_buffer), 0, gl_unsigned_byte, joints.size(), "VEC4");
  const int weights_accessor = d.normalized(weights, gl_unsigned_byte, "VEC4");
  Bytes ibm;
  for (const auto& m : inverse_bind) {
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) put(ibm, static_cast<float>(m[c][r]));
    }
  }
  const int ibm_accessor = d.accessor(d.view(ibm, std::nullopt), 0, gl_float, 2, "MAT4");
  const glm::dvec3 color(0.3, 0.9, 0.5);
  json primitive = {
      {"attributes",
       {{"POSITION", d.floats(bind, "VEC3")}, {"JOINTS_0", joints_accessor}, {"WEIGHTS_0", weights_accessor}}},
      {"indices", d.indices(indices, gl_unsigned_short)},
      {"material", emissive_material(d, color, two_sided)}};
  const int mesh = d.add("meshes", {{"primitives", json::array({primitive})}});
  const int joint1 =
      d.add("nodes", {{"name", "joint 1"}, {"translation", {0, 0.5, 0}}, {"rotation", quat(joint1_rotation)}});
  const int joint0 =
      d.add("nodes", {{"name", "joint 0"}, {"translation", vec(joint0_translation)}, {"children", {joint1}}});
  const int skin =
      d.add("skins", {{"joints", {joint0, joint1}}, {"inverseBindMatrices", ibm_accessor}, {"skeleton", joint0}});
  const int skinned = d.add("nodes", {{"name", "skinned strip"}, {"mesh", mesh}, {"skin", skin}});
  add_scene(d, {stage.camera_node, joint0, skinned});
  std::vector<glm::dvec3> posed;
  for (std::size_t i = 0; i < bind.size(); ++i) {
    posed.emplace_back(joint_matrix[vertex_joint[i]] * glm::dvec4(bind[i], 1.0));
  }
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "a strip of two quads skinned to two joints (JOINTS_0 ubyte, WEIGHTS_0 normalized ubyte, inverse bind "
      "matrices): joint 0 translated, joint 1 its child turned 60 degrees about Z; the strip covers its vertices "
      "moved by jointWorld x inverseBind of their joint (the skinned node's own transform does not apply)";
  f.renders.push_back(
      render_case("default", stage.view, {triangles("skinned strip", stage.view, posed, indices, color)}));
  return f;
}

Fixture animation(const fs::path& folder) {
  Document d("animation");
  Stage stage = orthographic_stage(d);
  const glm::dvec3 flag_color(0.95, 0.6, 0.2), morph_color(0.3, 0.6, 0.95);
  MeshData m;
  m.positions = flag;
  m.material = emissive_material(d, flag_color, two_sided);
  const int flag_mesh = add_mesh(d, m);
  const glm::dvec3 rest_translation(-0.5, 0.2, 0);
  const int flag_node =
      d.add("nodes", {{"name", "animated flag"}, {"mesh", flag_mesh}, {"translation", vec(rest_translation)}});
  // A morphed square whose weight is animated.
  const std::vector<glm::dvec3> base = {{0, 0, 0}, {0.4, 0, 0}, {0.4, 0.3, 0}, {0, 0.3, 0}};
  const std::vector<glm::dvec3> delta = {{0, 0, 0}, {0, 0, 0}, {0.3, 0.3, 0}, {0, 0.3, 0}};
  json primitive = {{"attributes", {{"POSITION", d.floats(base, "VEC3")}}},
                    {"targets", json::array({{{"POSITION", d.floats(delta, "VEC3")}}})},
                    {"indices", d.indices({0, 1, 2, 0, 2, 3}, gl_unsigned_byte)},
                    {"material", emissive_material(d, morph_color, two_sided)}};
  const int morph_mesh = d.add("meshes", {{"primitives", json::array({primitive})}, {"weights", {0.0}}});
  const glm::dvec3 morph_translation(0.2, -0.9, 0);
  const int morph_node =
      d.add("nodes", {{"name", "animated weights"}, {"mesh", morph_mesh}, {"translation", vec(morph_translation)}});

  // rotation: LINEAR, signed byte normalised quaternions, 0 -> 180 degrees about Z over [0, 1]
  const std::vector<double> rotation_times = {0.0, 1.0};
  const std::vector<glm::dvec4> rotation_keys = {{0, 0, 0, 1}, {0, 0, 1, 0}};
  // translation: STEP, float, jumps at 0.75
  const std::vector<double> step_times = {0.0, 0.75};
  const std::vector<glm::dvec3> step_keys = {rest_translation, rest_translation + glm::dvec3(0.8, 0, 0)};
  // scale: CUBICSPLINE, float (in-tangent, value, out-tangent per key)
  const std::vector<double> cubic_times = {0.0, 1.0};
  const std::vector<glm::dvec3> cubic_values = {{1, 1, 1}, {1.6, 0.6, 1}};
  const std::vector<glm::dvec3> cubic_in = {{0, 0, 0}, {0.5, 0, 0}}, cubic_out = {{0.8, -0.4, 0}, {0, 0, 0}};
  // weights: LINEAR, signed short normalised, 0 -> 1 over [0, 1]
  const std::vector<double> weight_times = {0.0, 1.0};
  const std::vector<double> weight_keys = {0.0, 1.0};

  std::vector<std::vector<double>> rotation_elements;
  for (const auto& q : rotation_keys) rotation_elements.push_back({q.x, q.y, q.z, q.w});
  std::vector<glm::dvec3> cubic_output;
  for (std::size_t k = 0; k < cubic_values.size(); ++k)
    cubic_output.insert(cubic_output.end(), {cubic_in[k], cubic_values[k], cubic_out[k]});
  std::vector<std::vector<double>> weight_elements;
  for (double w : weight_keys) weight_elements.push_back({w});
  json samplers = json::array({
      {{"input", d.scalars(rotation_times)},
       {"output", d.normalized(rotation_elements, gl_byte, "VEC4", std::nullopt)},
       {"interpolation", "LINEAR"}},
      {{"input", d.scalars(step_times)},
       {"output", d.floats(step_keys, "VEC3", std::nullopt, false)},
       {"interpolation", "STEP"}},
      {{"input", d.scalars(cubic_times)},
       {"output", d.floats(cubic_output, "VEC3", std::nullopt, false)},
       {"interpolation", "CUBICSPLINE"}},
      {{"input", d.scalars(weight_times)},
       {"output", d.normalized(weight_elements, gl_short, "SCALAR", std::nullopt)},
       {"interpolation", "LINEAR"}},
  });
  json channels = json::array({
      {{"sampler", 0}, {"target", {{"node", flag_node}, {"path", "rotation"}}}},
      {{"sampler", 1}, {"target", {{"node", flag_node}, {"path", "translation"}}}},
      {{"sampler", 2}, {"target", {{"node", flag_node}, {"path", "scale"}}}},
      {{"sampler", 3}, {"target", {{"node", morph_node}, {"path", "weights"}}}},
  });
  d.add("animations", {{"name", "everything"}, {"samplers", samplers}, {"channels", channels}});
  add_scene(d, {stage.camera_node, flag_node, morph_node});

  // The generator's own sampling (glTF 2.0, "Animations"), clamped to each sampler's key range.
  const auto segment_of = [](const std::vector<double>& times, double t) {
    std::size_t k = 0;
    while (k + 1 < times.size() && times[k + 1] <= t) ++k;
    const std::size_t next = std::min(k + 1, times.size() - 1);
    const double span = times[next] - times[k];
    const double u = next == k || span <= 0 ? 0.0 : std::clamp((t - times[k]) / span, 0.0, 1.0);
    return std::make_tuple(k, next, u, span);
  };
  const auto pose = [&](std::optional<double> time) {
    glm::dvec3 translation = rest_translation, scale(1.0);
    glm::dquat rotation(1, 0, 0, 0);
    double weight = 0.0;
    if (time) {
      const double t = *time;
      auto [k, next, u, span] = segment_of(rotation_times, t);
      const auto decode = [](const glm::dvec4& q) {
        return glm::normalize(glm::dquat(quantized(q.w, gl_byte), quantized(q.x, gl_byte), quantized(q.y, gl_byte),
                                         quantized(q.z, gl_byte)));
      };
      rotation = glm::slerp(decode(rotation_keys[k]), decode(rotation_keys[next]), u);
      auto [sk, snext, su, sspan] = segment_of(step_times, t);
      (void)snext;
      (void)su;
      (void)sspan;
      translation = step_keys[sk];
      auto [ck, cnext, cu, cspan] = segment_of(cubic_times, t);
      const double u2 = cu * cu, u3 = u2 * cu;
      scale = (2 * u3 - 3 * u2 + 1) * cubic_values[ck] + (u3 - 2 * u2 + cu) * cspan * cubic_out[ck] +
              (-2 * u3 + 3 * u2) * cubic_values[cnext] + (u3 - u2) * cspan * cubic_in[cnext];
      if (cnext == ck) scale = cubic_values[ck];
      auto [wk, wnext, wu, wspan] = segment_of(weight_times, t);
      (void)wspan;
      weight = glm::mix(quantized(weight_keys[wk], gl_short), quantized(weight_keys[wnext], gl_short), wu);
    }
    return std::make_tuple(trs(translation, rotation, scale), weight);
  };
  Fixture f;
  f.file = d.write(folder, Container::gltf);
  f.description =
      "one animation: a triangle's rotation (LINEAR, signed byte normalised quaternions, 0 to 180 degrees about Z), "
      "translation (STEP at 0.75 s) and scale (CUBICSPLINE with tangents), and a square's morph weight (LINEAR, "
      "signed short normalised, 0 to 1); without --time the nodes' own transforms and weights apply, with "
      "--time T each shape covers its pose sampled at T (clamped to the keys' range)";
  const std::vector<std::optional<double>> times = {std::nullopt, 0.0, 0.5, 0.8, 1.0, 2.5};
  for (const auto& time : times) {
    const auto [world, weight] = pose(time);
    std::vector<glm::dvec3> morphed;
    for (std::size_t i = 0; i < base.size(); ++i) morphed.push_back(base[i] + weight * delta[i] + morph_translation);
    json shapes = {
        triangles("animated triangle", stage.view, transformed(world, flag), {0, 1, 2}, flag_color),
        triangles("square with animated morph weight", stage.view, morphed, {0, 1, 2, 0, 2, 3}, morph_color)};
    json options = json::object();
    if (time) options["time"] = *time;
    f.renders.push_back(render_case(time ? fmt::format("--time {}", *time) : "no --time", stage.view, shapes, options));
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: glint_gltf_fixture_generator OUTPUT_FOLDER\n";
    return 2;
  }
  try {
    const fs::path folder = argv[1];
    // The folder is this program's alone: clear what an earlier run wrote so no stale fixture lingers.
    if (fs::exists(folder / "index.json")) fs::remove_all(folder);
    fs::create_directories(folder);
    std::vector<Fixture> fixtures;
    fixtures.push_back(buffers(folder, "buffers_external", Container::gltf, "an external .bin file"));
    fixtures.push_back(buffers(folder, "buffers_data_uri", Container::gltf_embedded, "a data: URI buffer"));
    fixtures.push_back(buffers(folder, "buffers_glb", Container::glb, "a GLB's BIN chunk"));
    fixtures.push_back(buffers(
        folder, "buffers_glb_without_bin", Container::glb_without_bin,
        "a GLB without a BIN chunk (its buffer is an external .bin; the validator warns about data: URIs in a GLB)"));
    fixtures.push_back(images(folder, "images_external", Container::gltf, ImageStore::file, "an external .png file"));
    fixtures.push_back(
        images(folder, "images_data_uri", Container::gltf_embedded, ImageStore::data_uri, "a data:image/png URI"));
    fixtures.push_back(images(folder, "images_buffer_view", Container::gltf, ImageStore::buffer_view,
                              "a bufferView of a .gltf's external buffer"));
    fixtures.push_back(
        images(folder, "images_glb", Container::glb, ImageStore::buffer_view, "a bufferView in a GLB's BIN chunk"));
    fixtures.push_back(component_types(folder));
    fixtures.push_back(interleaved(folder));
    fixtures.push_back(sparse(folder));
    fixtures.push_back(primitive_modes(folder));
    fixtures.push_back(node_hierarchy(folder));
    fixtures.push_back(mirrored_nodes(folder));
    fixtures.push_back(double_sided(folder));
    fixtures.push_back(scenes(folder));
    fixtures.push_back(cameras(folder));
    fixtures.push_back(base_color(folder));
    fixtures.push_back(emissive(folder));
    fixtures.push_back(alpha_modes(folder));
    fixtures.push_back(samplers(folder));
    fixtures.push_back(texture_transform(folder));
    fixtures.push_back(lights_directional(folder));
    fixtures.push_back(lights_positional(folder, false));
    fixtures.push_back(lights_positional(folder, true));
    fixtures.push_back(morph_targets(folder));
    fixtures.push_back(skins(folder));
    fixtures.push_back(animation(folder));

    json index = json::array();
    for (const Fixture& f : fixtures) {
      const std::string stem = fs::path(f.file).stem().string();
      json expect = {{"file", f.file},
                     {"description", f.description},
                     {"needs", f.needs},
                     {"edge_margin_px", edge_margin_px},
                     {"renders", f.renders}};
      std::ofstream out(folder / (stem + ".expect.json"));
      out << expect.dump(1) << '\n';
      if (!out) throw std::runtime_error("cannot write " + (folder / (stem + ".expect.json")).string());
      index.push_back({{"name", stem}, {"file", f.file}, {"expect", stem + ".expect.json"}});
    }
    std::ofstream out(folder / "index.json");
    out << json{{"fixtures", index}}.dump(1) << '\n';
    if (!out) throw std::runtime_error("cannot write index.json");
  } catch (const std::exception& error) {
    std::cerr << "glint_gltf_fixture_generator: " << error.what() << '\n';
    return 1;
  }
  return 0;
}
