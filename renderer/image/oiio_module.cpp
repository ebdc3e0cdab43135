// The one file that includes OpenImageIO. It is built as a module of its own, libglint_oiio.so, which
// oiio_codec.cpp loads with dlopen the first time a path needs it (docs/dev/architecture.md, "image": Debian's
// libOpenImageIO costs ~200 ms and 128 MiB to load, so a render that writes PNG and EXR from a scene without image
// textures never loads it). The module exports one symbol, glint_oiio_codec_v2; everything else here is hidden, and the
// glint functions it calls (errors, quantisation, decoding tables) resolve to the executable's own copies.
//
// Choices made here:
// - TIFF follows EncodeOptions::bit_depth like PNG (8 or 16-bit, the same encoded codes), with alpha marked
//   unassociated (write_image un-premultiplies for it, docs/dev/architecture.md "Alpha"). JPEG is always 8-bit RGB;
//   alpha in a JPEG is a UsageError.
// - Neither format stores arbitrary metadata: "Software" goes to the Software tag and every other key into
//   ImageDescription as one JSON object, which read_oiio_metadata expands again.
// - Reading: integer data is taken as sRGB-encoded (or as the file's own gamma or linear space when it names
//   one), float data as linear.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <nlohmann/json.hpp>
#include <system_error>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/base/strict_json.h"
#include "renderer/image/color.h"
#include "renderer/image/oiio_codec.h"
#include "renderer/image/quantize.h"

namespace glint::image_io_detail {
namespace oiio_module {
namespace {
namespace fs = std::filesystem;
using OIIO::ImageInput;
using OIIO::ImageOutput;
using OIIO::ImageSpec;
using OIIO::TypeDesc;

constexpr int jpeg_quality = 95;

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// Where each of R, G, B, A comes from in a file's channels; -1: not present (alpha then reads as opaque).
struct ChannelMap {
  int source[4];
};

ChannelMap map_channels(const ImageSpec& spec) {
  int alpha = spec.alpha_channel;
  if (alpha < 0 && (spec.nchannels == 2 || spec.nchannels == 4)) alpha = spec.nchannels - 1;
  const int colour_channels = spec.nchannels - (alpha >= 0 ? 1 : 0);
  ChannelMap map{};
  if (colour_channels >= 3) {
    map = {{0, 1, 2, alpha}};
  } else {
    map = {{0, 0, 0, alpha}};  // gray (or gray + alpha) spread to RGB
  }
  return map;
}

// OpenImageIO's messages may span lines ("Read error ...\nPNG read error ..."); glint's errors are one line.
std::string one_line(std::string message) {
  while (!message.empty() && message.back() == '\n') message.pop_back();
  for (std::size_t at = message.find('\n'); at != std::string::npos; at = message.find('\n', at)) {
    message.replace(at, 1, "; ");
  }
  return message;
}

struct OpenedInput {
  // Declared before `input`, which reads through it until it is destroyed.
  std::unique_ptr<OIIO::Filesystem::IOMemReader> memory;
  std::unique_ptr<ImageInput> input;
  ImageSpec spec;
  std::string name;     // what error messages call the image: the file, or empty for bytes in memory
  std::string failure;  // how they begin
};

// `memory`, when given, is what OpenImageIO reads; `format_name` then only chooses the reader by its extension.
OpenedInput open_input(const std::string& format_name, std::string name, std::string failure,
                       std::unique_ptr<OIIO::Filesystem::IOMemReader> memory) {
  ImageSpec config;
  // OpenImageIO otherwise premultiplies PNG/TIFF colour by alpha on read (docs/dev/numerics.md, "Platform facts") in
  // 8 or 16 bits; glint premultiplies the decoded linear values itself, in float, and textures stay straight.
  config.attribute("oiio:UnassociatedAlpha", 1);
  if (memory) {
    // With a config, OpenImageIO 2.4's open() did not hand its proxy argument to the PNG reader; this it does.
    OIIO::Filesystem::IOProxy* proxy = memory.get();
    config.attribute("oiio:ioproxy", TypeDesc::PTR, &proxy);
  }
  auto input = ImageInput::open(format_name, &config);
  if (!input) throw InputError(name, "", fmt::format("{}: {}", failure, one_line(OIIO::geterror())));
  ImageSpec spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw InputError(name, "", fmt::format("{}: it has no pixels", failure));
  if (spec.depth > 1) throw InputError(name, "", fmt::format("{}: volume images are not supported", failure));
  return {std::move(memory), std::move(input), std::move(spec), std::move(name), std::move(failure)};
}

OpenedInput open_input(const fs::path& file) {
  return open_input(file.string(), file.string(), "cannot read image", nullptr);
}

template <typename T>
std::vector<T> read_all(OpenedInput& opened, TypeDesc type) {
  const ImageSpec& spec = opened.spec;
  std::vector<T> samples(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) *
                         static_cast<std::size_t>(spec.nchannels));
  if (!opened.input->read_image(0, 0, 0, spec.nchannels, type, samples.data()))
    throw InputError(opened.name, "", fmt::format("{}: {}", opened.failure, one_line(opened.input->geterror())));
  return samples;
}

// The transfer curve integer data in this file was encoded with.
struct FileTransfer {
  enum Kind { srgb, gamma, linear };
  Kind kind = srgb;
  double exponent = 2.2;  // for gamma
};

FileTransfer file_transfer(const ImageSpec& spec) {
  const std::string space = lowercase(spec.get_string_attribute("oiio:ColorSpace"));
  if (space == "linear" || space == "scene_linear" || space == "lin_srgb") return {FileTransfer::linear, 1.0};
  if (space.rfind("gamma", 0) == 0) {
    const double gamma = spec.get_float_attribute("oiio:Gamma", 2.2f);
    if (gamma > 0.0) return {FileTransfer::gamma, gamma};
  }
  return {};
}

std::vector<float> colour_table(int bits, const FileTransfer& transfer) {
  switch (transfer.kind) {
    case FileTransfer::srgb:
      return decode_table(bits, Transfer::srgb, 2.2);
    case FileTransfer::gamma:
      return decode_table(bits, Transfer::gamma, transfer.exponent);
    case FileTransfer::linear:
      return decode_table(bits, Transfer::gamma, 1.0);
  }
  return decode_table(bits, Transfer::srgb, 2.2);
}

template <typename Code>
Image decode_integer(const std::vector<Code>& samples, const ImageSpec& spec, int bits) {
  const std::vector<float> colour = colour_table(bits, file_transfer(spec));
  const float alpha_scale = 1.0f / static_cast<float>((1 << bits) - 1);
  const ChannelMap map = map_channels(spec);
  Image image(spec.width, spec.height);
  const auto channels = static_cast<std::size_t>(spec.nchannels);
  for (std::size_t i = 0, n = static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height); i < n;
       ++i) {
    const Code* in = samples.data() + i * channels;
    float* out = image.rgba.data() + i * 4;
    for (int c = 0; c < 3; ++c) out[c] = colour[in[map.source[c]]];
    out[3] = map.source[3] >= 0 ? static_cast<float>(in[map.source[3]]) * alpha_scale : 1.0f;
  }
  return image;
}

Image decode_float(const std::vector<float>& samples, const ImageSpec& spec) {
  const ChannelMap map = map_channels(spec);
  Image image(spec.width, spec.height);
  const auto channels = static_cast<std::size_t>(spec.nchannels);
  for (std::size_t i = 0, n = static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height); i < n;
       ++i) {
    const float* in = samples.data() + i * channels;
    float* out = image.rgba.data() + i * 4;
    for (int c = 0; c < 3; ++c) out[c] = in[map.source[c]];
    out[3] = map.source[3] >= 0 ? in[map.source[3]] : 1.0f;
  }
  return image;
}

}  // namespace

void write_oiio(const Image& image, const fs::path& file, const EncodeOptions& options) {
  const std::string name = output_display_name(file);
  // By the output's name: `file` may be a held temporary, /proc/self/fd/N (renderer/base/atomic_file.h).
  const std::string extension = lowercase(final_path_for(file).extension().string());
  const bool jpeg = extension == ".jpg" || extension == ".jpeg";
  const bool tiff = extension == ".tif" || extension == ".tiff";
  if (!jpeg && !tiff) throw OutputError(name, fmt::format("no writer for '{}' files", extension));
  if (jpeg && options.write_alpha)
    throw UsageError("JPEG cannot store alpha (a transparent background); write .png, .exr or .tif instead");
  const int bit_depth = jpeg ? 8 : options.bit_depth;
  if (bit_depth != 8 && bit_depth != 16)
    throw UsageError(fmt::format("TIFF cannot be written with bit depth {} (use 8 or 16)", bit_depth));
  const int channels = options.write_alpha ? 4 : 3;

  const TypeDesc type = bit_depth == 16 ? TypeDesc::UINT16 : TypeDesc::UINT8;
  ImageSpec spec(image.width, image.height, channels, type);
  if (channels == 4) {
    spec.alpha_channel = 3;
    spec.attribute("oiio:UnassociatedAlpha", 1);  // the samples are straight; say so, do not convert
  }
  if (options.transfer == Transfer::srgb) {
    spec.attribute("oiio:ColorSpace", "sRGB");
  } else {
    spec.attribute("oiio:ColorSpace", fmt::format("Gamma{:g}", options.gamma));
    spec.attribute("oiio:Gamma", static_cast<float>(options.gamma));
  }
  if (jpeg) {
    spec.attribute("Compression", fmt::format("jpeg:{}", jpeg_quality));
    // Full-resolution chroma: a render's colour edges are sharp, and 4:2:0 smears them by up to 16 levels.
    spec.attribute("jpeg:subsampling", "4:4:4");
  } else {
    spec.attribute("Compression", "zip");
  }
  nlohmann::json description = nlohmann::json::object();
  for (const auto& [key, value] : options.metadata) {
    if (key == "Software") {
      spec.attribute("Software", value);
    } else {
      description[key] = value;
    }
  }
  if (!description.empty()) spec.attribute("ImageDescription", json_text(description));

  // Declared before the writer, which may still write into it as it is destroyed.
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput memory(encoded);
  auto output = ImageOutput::create(jpeg ? "jpeg" : "tiff");
  if (!output) throw OutputError(name, fmt::format("cannot write: {}", OIIO::geterror()));
  // JPEG is encoded into memory, then written by glint with every write checked: OpenImageIO 2.4's JPEG writer lets
  // libjpeg exit() the process on a write error (a full disk), leaving its temporary behind (found by
  // tests/tools/fault_injection_test.sh). Not TIFF: libtiff's patched-up offsets come out wrong through 2.4's
  // in-memory output, and its write errors are reported.
  if (jpeg && !(output->supports("ioproxy") && output->set_ioproxy(&memory)))
    throw OutputError(name, "cannot write: OpenImageIO's JPEG writer cannot encode into memory");
  bool written = false;
  errno = 0;
  if (bit_depth == 16) {
    const std::vector<std::uint16_t> codes = quantize16(image, options, channels);
    written = output->open(file.string(), spec) && output->write_image(type, codes.data());
  } else {
    const std::vector<std::uint8_t> codes = quantize8(image, options, channels);
    written = output->open(file.string(), spec) && output->write_image(type, codes.data());
  }
  const int write_errno = errno;
  written = output->close() && written;
  if (!written) {
    std::string message = message_naming_output(output->geterror(), file);
    // libtiff reports a header it could not write as a file it could not open; the system's reason is in errno. Only
    // the errors of writing a file are named, so that a stale errno from elsewhere is not.
    const bool write_error = write_errno == ENOSPC || write_errno == EDQUOT || write_errno == EFBIG ||
                             write_errno == EIO || write_errno == EROFS || write_errno == EACCES;
    const std::string reason = write_error ? std::generic_category().message(write_errno) : std::string();
    if (!reason.empty() && message.find(reason) == std::string::npos) message += ": " + reason;
    throw OutputError(name, "cannot write: " + message);
  }
  if (jpeg) write_whole_file(file, encoded);
}

Image read_oiio(const fs::path& file, ImageFileInfo* info) {
  OpenedInput opened = open_input(file);
  const TypeDesc format = opened.spec.format;
  // With oiio:UnassociatedAlpha set on open, OpenImageIO leaves straight samples as they are and says so with the
  // same attribute; samples it does not mark are associated, as a TIFF with associated ExtraSamples stores them.
  const bool has_alpha = map_channels(opened.spec).source[3] >= 0;
  const bool straight = has_alpha && opened.spec.get_int_attribute("oiio:UnassociatedAlpha", 0) != 0;
  if (info) {
    const ChannelMap map = map_channels(opened.spec);
    const FileTransfer transfer = file_transfer(opened.spec);
    *info = ImageFileInfo{opened.input->format_name(),
                          map.source[0] == map.source[1] ? 1 : 3,
                          map.source[3] >= 0,
                          static_cast<int>(format.size() * 8),
                          format.is_floating_point(),
                          transfer.kind == FileTransfer::srgb ? Transfer::srgb : Transfer::gamma,
                          transfer.kind == FileTransfer::srgb ? 2.2 : transfer.exponent,
                          has_alpha && !straight};
    if (info->floating_point) {
      info->transfer = Transfer::gamma;
      info->gamma = 1.0;
    }
  }
  Image image;
  if (format.is_floating_point()) {
    image = decode_float(read_all<float>(opened, TypeDesc::FLOAT), opened.spec);
  } else if (format.size() == 1) {
    image = decode_integer(read_all<std::uint8_t>(opened, TypeDesc::UINT8), opened.spec, 8);
  } else {
    image = decode_integer(read_all<std::uint16_t>(opened, TypeDesc::UINT16), opened.spec, 16);
  }
  if (straight) premultiply_alpha(image);
  return image;
}

std::map<std::string, std::string> read_oiio_metadata(const fs::path& file) {
  const OpenedInput opened = open_input(file);
  std::map<std::string, std::string> metadata;
  for (const OIIO::ParamValue& attribute : opened.spec.extra_attribs) {
    if (attribute.type() == TypeDesc::STRING) metadata[attribute.name().string()] = attribute.get_string();
  }
  // Undo write_oiio's packing of the keys the format has no place for.
  const auto description = metadata.find("ImageDescription");
  if (description != metadata.end()) {
    const nlohmann::json packed = nlohmann::json::parse(description->second, nullptr, false);
    if (packed.is_object()) {
      for (const auto& [key, value] : packed.items()) {
        if (value.is_string()) metadata[key] = value.get<std::string>();
      }
      metadata.erase("ImageDescription");
    }
  }
  return metadata;
}

namespace {

Rgba8Image texture_from(OpenedInput& opened, long long max_pixels, const std::string& name) {
  const ImageSpec& spec = opened.spec;
  if (exceeds_pixel_budget(spec.width, spec.height, max_pixels)) {
    throw InputError(name, "", "cannot decode image: " + more_pixels_than_budget(spec.width, spec.height, max_pixels));
  }
  const ChannelMap map = map_channels(spec);
  const auto channels = static_cast<std::size_t>(spec.nchannels);
  const std::size_t pixel_count = static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height);
  Rgba8Image texture{spec.width, spec.height, std::vector<unsigned char>(pixel_count * 4)};

  if (spec.format.is_floating_point()) {
    // Float files (EXR, HDR) hold linear values; an SRGB8_ALPHA8 texture wants them encoded first.
    const std::vector<float> samples = read_all<float>(opened, TypeDesc::FLOAT);
    const ColorQuantizer quantizer(Transfer::srgb, 2.2, false);
    for (std::size_t i = 0; i < pixel_count; ++i) {
      const float* in = samples.data() + i * channels;
      unsigned char* out = texture.rgba.data() + i * 4;
      for (int c = 0; c < 3; ++c) out[c] = quantizer.to8(in[map.source[c]], 0, 0, c);
      out[3] = map.source[3] >= 0 ? ColorQuantizer::alpha_to8(in[map.source[3]]) : 255;
    }
    return texture;
  }
  // Integer files are taken as sRGB-encoded already; OpenImageIO rounds 16-bit codes to 8-bit ones.
  const std::vector<std::uint8_t> samples = read_all<std::uint8_t>(opened, TypeDesc::UINT8);
  for (std::size_t i = 0; i < pixel_count; ++i) {
    const std::uint8_t* in = samples.data() + i * channels;
    unsigned char* out = texture.rgba.data() + i * 4;
    for (int c = 0; c < 3; ++c) out[c] = in[map.source[c]];
    out[3] = map.source[3] >= 0 ? in[map.source[3]] : 255;
  }
  return texture;
}

}  // namespace

Rgba8Image read_texture_oiio(const fs::path& file, long long max_pixels) {
  OpenedInput opened = open_input(file);
  return texture_from(opened, max_pixels, file.string());
}

Rgba8Image read_texture_oiio_memory(std::span<const unsigned char> bytes, std::string_view extension,
                                    long long max_pixels) {
  // OpenImageIO picks the reader by the name's extension; the bytes themselves come through the proxy.
  auto memory = std::make_unique<OIIO::Filesystem::IOMemReader>(bytes.data(), bytes.size());
  OpenedInput opened = open_input(fmt::format("memory.{}", extension), "", "cannot decode image", std::move(memory));
  return texture_from(opened, max_pixels, "");
}

bool color_map_oiio(std::span<const float> values, int width, int height, const std::string& map_name,
                    std::vector<float>& rgb) {
  const ImageSpec spec(width, height, 1, TypeDesc::FLOAT);
  OIIO::ImageBuf source(spec, const_cast<float*>(values.data()));  // read only: color_map never writes its source
  OIIO::ImageBuf mapped;
  if (!OIIO::ImageBufAlgo::color_map(mapped, source, 0, map_name)) return false;
  rgb.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  return mapped.get_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, 3), TypeDesc::FLOAT, rgb.data());
}

}  // namespace oiio_module
}  // namespace glint::image_io_detail

extern "C" __attribute__((visibility("default"))) const glint::image_io_detail::OiioCodec* glint_oiio_codec_v2() {
  namespace module = glint::image_io_detail::oiio_module;
  static const glint::image_io_detail::OiioCodec codec{module::write_oiio,
                                                       module::read_oiio,
                                                       module::read_oiio_metadata,
                                                       module::read_texture_oiio,
                                                       module::read_texture_oiio_memory,
                                                       module::color_map_oiio};
  return &codec;
}
