// EXR through OpenEXR directly (docs/dev/architecture.md, "image"): linear values as rendered, half or float,
// ZIP-compressed. OpenEXR reports every failure as an exception (Iex::BaseExc, a std::exception); each entry point
// turns it into glint's OutputError or InputError naming the file.
#include "renderer/image/exr_codec.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/openexr.h>
#include <fmt/format.h>

#if defined(__x86_64__)
#include <cpuid.h>
#include <immintrin.h>
#endif

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/image/quantize.h"

namespace glint::image_io_detail {
namespace {
namespace fs = std::filesystem;

constexpr float half_max = 65504.0f;
// zlib level 1 rather than OpenEXR's default 4: on an 800x600 half frame 20 ms against 27 ms, for a file 12 %
// larger (the same trade as for PNG).
constexpr int exr_zip_level = 1;
constexpr const char* channel_name[4] = {"R", "G", "B", "A"};

// Glint's policy for values beyond the half range (docs/dev/numerics.md, "Half floats"): clamp to +-65504. OpenEXR's
// own conversion would make anything from 65520 up +Inf, which a later tone map or comparison cannot recover from.
Imath::half to_half(float value) {
  return Imath::half(std::clamp(value, -half_max, half_max));
}

#if defined(__x86_64__)
// Built for F16C whatever the rest is built for, and called only where the CPU has it: one conversion instruction
// for eight values, where Imath::half built for the baseline x86-64 takes a dozen branchy steps for each (3 of the
// 17 ms of an 800x600 half EXR). The same rounding, to nearest even (tested against Imath's own conversion).
__attribute__((target("avx,f16c"))) std::size_t to_halves_f16c(const float* values, std::uint16_t* halves,
                                                               std::size_t count) {
  const __m256 lowest = _mm256_set1_ps(-half_max), highest = _mm256_set1_ps(half_max);
  std::size_t i = 0;
  for (; i + 8 <= count; i += 8) {
    const __m256 clamped = _mm256_min_ps(_mm256_max_ps(_mm256_loadu_ps(values + i), lowest), highest);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(halves + i),
                     _mm256_cvtps_ph(clamped, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC));
  }
  return i;
}

// AVX as the compiler's runtime check sees it (the OS saves the registers too); F16C from CPUID leaf 1, which clang's
// __builtin_cpu_supports does not name.
bool has_f16c() {
  static const bool present = [] {
    unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
    return __builtin_cpu_supports("avx") && __get_cpuid(1, &eax, &ebx, &ecx, &edx) != 0 && (ecx & bit_F16C) != 0;
  }();
  return present;
}
#endif

// The header(s) parsed first by OpenEXRCore, the C library OpenEXR 3 is fuzzed through (OSS-Fuzz), with its strict
// header checks: every attribute's size against the file and against what its type holds, names, windows. The C++
// Imf::Header parser of OpenEXR 3.1 trusts declared sizes (it allocates and clears an opaque attribute's size before
// reading it) and reads a channel list to its end whatever size it declares, so on a hostile file it walks the
// header differently from any check of the sizes alone: the image-file fuzzer found a 240-byte file whose channel
// list ended early and whose next "attribute" declared 1.9 GB. A file the core library refuses never reaches it.
// Every allocation the core library makes is capped, so that it cannot be made to allocate without bound either.
constexpr std::size_t exr_core_allocation_cap = std::size_t{64} << 20;
// What the C++ reader allocates from the header before it reads a pixel, bounded here: one chunk's unpacked bytes
// for its decompressor (a 2^25-pixel-wide line of many channels, times DWAB's 256 lines, asked for 1.6 GB: the
// fuzzer's second EXR finding), and the chunk offset table, which the file must hold.
constexpr std::uint64_t exr_chunk_bytes_cap = std::uint64_t{256} << 20;

void* capped_allocation(std::size_t bytes) {
  return bytes > exr_core_allocation_cap ? nullptr : std::malloc(bytes);
}

struct CoreContext {
  exr_context_t context = nullptr;
  CoreContext() = default;
  CoreContext(const CoreContext&) = delete;
  CoreContext& operator=(const CoreContext&) = delete;
  ~CoreContext() { exr_finish(&context); }
};

}  // namespace

namespace {

// OpenEXRCore reading from bytes in memory (a texture read once, beneath its folder) instead of a file.
struct MemoryStream {
  std::span<const unsigned char> bytes;
};

std::int64_t read_memory(exr_const_context_t, void* user, void* buffer, std::uint64_t size, std::uint64_t offset,
                         exr_stream_error_func_ptr_t) {
  const std::span<const unsigned char> bytes = static_cast<const MemoryStream*>(user)->bytes;
  if (offset >= bytes.size()) return 0;
  const std::uint64_t count = std::min<std::uint64_t>(size, bytes.size() - offset);
  std::memcpy(buffer, bytes.data() + offset, count);
  return static_cast<std::int64_t>(count);
}

std::int64_t memory_size(exr_const_context_t, void* user) {
  return static_cast<std::int64_t>(static_cast<const MemoryStream*>(user)->bytes.size());
}

// The check, on the file `name` or, when `memory` is given, on those bytes (`name` then only names them).
void check_exr_header_of(const fs::path& name, const MemoryStream* memory) {
  const fs::path& file = name;
  thread_local std::string core_message;
  core_message.clear();
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = [](exr_const_context_t, exr_result_t, const char* message) {
    if (core_message.empty() && message) core_message = message;
  };
  init.alloc_fn = capped_allocation;
  init.free_fn = std::free;
  init.max_image_width = init.max_image_height = static_cast<int>(max_float_image_pixels);
  init.flags = EXR_CONTEXT_FLAG_STRICT_HEADER;
  if (memory) {
    init.user_data = const_cast<MemoryStream*>(memory);  // only read from: read_memory and memory_size take it so
    init.read_fn = read_memory;
    init.size_fn = memory_size;
  }
  const auto refuse = [&file](const std::string& why) {
    return InputError(file.string(), "", "cannot read EXR: " + why);
  };
  CoreContext core;
  const exr_result_t result = exr_start_read(&core.context, file.c_str(), &init);
  if (result != EXR_ERR_SUCCESS)
    throw refuse(core_message.empty() ? std::string(exr_get_default_error_message(result)) : core_message);
  std::error_code size_error;
  const auto file_size = memory ? memory->bytes.size() : static_cast<std::uint64_t>(fs::file_size(file, size_error));
  int parts = 0;
  if (exr_get_count(core.context, &parts) != EXR_ERR_SUCCESS) throw refuse("no parts");
  for (int part = 0; part < parts; ++part) {
    exr_attr_box2i_t window{};
    std::uint64_t chunk_bytes = 0;
    std::int32_t chunks = 0;
    if (exr_get_data_window(core.context, part, &window) != EXR_ERR_SUCCESS ||
        exr_get_chunk_unpacked_size(core.context, part, &chunk_bytes) != EXR_ERR_SUCCESS ||
        exr_get_chunk_count(core.context, part, &chunks) != EXR_ERR_SUCCESS) {
      throw refuse(fmt::format("part {} has no data window or chunk layout", part));
    }
    const long long width = static_cast<long long>(window.max.x) - window.min.x + 1;
    const long long height = static_cast<long long>(window.max.y) - window.min.y + 1;
    if (width > 0 && height > 0 && exceeds_pixel_budget(width, height, max_float_image_pixels)) {
      throw InputError(file.string(), "",
                       "the EXR data window " + more_pixels_than_budget(width, height, max_float_image_pixels));
    }
    if (chunk_bytes > exr_chunk_bytes_cap) {
      throw refuse(fmt::format("one chunk unpacks to {} bytes, more than the {} glint decodes", chunk_bytes,
                               exr_chunk_bytes_cap));
    }
    if (!size_error && chunks > 0 && static_cast<std::uint64_t>(chunks) * 8 > file_size) {
      throw refuse(fmt::format("part {} declares {} chunks, whose offsets alone need more than the file's {} bytes",
                               part, chunks, file_size));
    }
  }
}

}  // namespace

void check_exr_header(const fs::path& file) {
  check_exr_header_of(file, nullptr);
}

void check_exr_header(std::span<const unsigned char> bytes, const fs::path& named_as) {
  const MemoryStream memory{bytes};
  check_exr_header_of(named_as, &memory);
}

namespace {

Image read_exr_pixels(const fs::path& file, ImageFileInfo* info) {
  check_exr_header(file);
  Imf::InputFile input(file.c_str());
  const Imath::Box2i window = input.header().dataWindow();
  // In 64 bits: a hostile window's corners are any two ints.
  const long long window_width = static_cast<long long>(window.max.x) - window.min.x + 1;
  const long long window_height = static_cast<long long>(window.max.y) - window.min.y + 1;
  if (window_width <= 0 || window_height <= 0) throw InputError(file.string(), "", "the EXR data window is empty");
  if (exceeds_pixel_budget(window_width, window_height, max_float_image_pixels)) {
    throw InputError(
        file.string(), "",
        "the EXR data window " + more_pixels_than_budget(window_width, window_height, max_float_image_pixels));
  }
  const auto width = static_cast<int>(window_width), height = static_cast<int>(window_height);
  Image image(width, height);

  const Imf::ChannelList& channels = input.header().channels();
  const bool has_colour = channels.findChannel("R") || channels.findChannel("G") || channels.findChannel("B");
  const bool luminance_only = !has_colour && channels.findChannel("Y");
  if (info) {
    const Imf::Channel* first = channels.begin() != channels.end() ? &channels.begin().channel() : nullptr;
    const int bits = first && first->type == Imf::HALF ? 16 : 32;
    const bool alpha = channels.findChannel("A") != nullptr;
    *info = ImageFileInfo{"exr", luminance_only ? 1 : 3, alpha, bits, true, Transfer::gamma, 1.0, alpha};
  }

  constexpr std::size_t x_stride = 4 * sizeof(float);
  const std::size_t y_stride = x_stride * static_cast<std::size_t>(width);
  char* base = reinterpret_cast<char*>(image.rgba.data());
  Imf::FrameBuffer frame;
  for (int c = 0; c < 4; ++c) {
    const char* name = luminance_only && c == 0 ? "Y" : channel_name[c];
    if (luminance_only && (c == 1 || c == 2)) continue;  // copied from Y below
    // Missing colour reads as 0 and missing alpha as 1 (opaque), as the fill values of the slices.
    frame.insert(name, Imf::Slice::Make(Imf::FLOAT, base + static_cast<std::size_t>(c) * sizeof(float), window,
                                        x_stride, y_stride, 1, 1, c == 3 ? 1.0 : 0.0));
  }
  input.setFrameBuffer(frame);
  input.readPixels(window.min.y, window.max.y);

  if (luminance_only) {
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) image.rgba[i + 1] = image.rgba[i + 2] = image.rgba[i];
  }
  return image;
}

}  // namespace

void to_halves(std::span<const float> values, std::span<std::uint16_t> halves) {
  GLINT_CHECK(halves.size() == values.size());
  std::size_t done = 0;
#if defined(__x86_64__)
  if (has_f16c()) done = to_halves_f16c(values.data(), halves.data(), values.size());
#endif
  for (std::size_t i = done; i < values.size(); ++i) halves[i] = to_half(values[i]).bits();
}

void write_exr(const Image& image, const fs::path& file, const EncodeOptions& options) {
  write_exr_layers(&image, FramePasses{}, file, options);
}

void write_exr_layers(const Image* color, const FramePasses& passes, const fs::path& file,
                      const EncodeOptions& options) {
  const std::string name = output_display_name(file);
  const int width = color ? color->width : passes.width;
  const int height = color ? color->height : passes.height;
  const int channels = options.write_alpha ? 4 : 3;
  const bool half = options.exr_type == ExrType::half;
  const Imf::PixelType pixel_type = half ? Imf::HALF : Imf::FLOAT;
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.zipCompressionLevel() = exr_zip_level;
    header.lineOrder() = Imf::INCREASING_Y;  // top row first, as Image stores it
    for (const auto& [key, value] : options.metadata) header.insert(key, Imf::StringAttribute(value));
    Imf::FrameBuffer frame;

    std::vector<std::uint16_t> halves;  // the bits of halves: OpenEXR reads the frame buffer as bytes
    if (color) {
      for (int c = 0; c < channels; ++c) header.channels().insert(channel_name[c], Imf::Channel(pixel_type));
      char* base = nullptr;
      std::size_t x_stride = 0;
      if (half) {
        halves.resize(color->rgba.size());
        static_assert(sizeof(Imath::half) == sizeof(std::uint16_t));
        to_halves(color->rgba, halves);
        base = reinterpret_cast<char*>(halves.data());
        x_stride = 4 * sizeof(Imath::half);
      } else {
        // OpenEXR only reads through a FrameBuffer's pointers when writing; the cast does not lead to a write.
        base = const_cast<char*>(reinterpret_cast<const char*>(color->rgba.data()));
        x_stride = 4 * sizeof(float);
      }
      const std::size_t y_stride = x_stride * static_cast<std::size_t>(width);
      const std::size_t sample_size = half ? sizeof(Imath::half) : sizeof(float);
      for (int c = 0; c < channels; ++c)
        frame.insert(channel_name[c],
                     Imf::Slice(pixel_type, base + static_cast<std::size_t>(c) * sample_size, x_stride, y_stride));
    }
    // The passes in float32 whatever --exr-type says (a half depth holds 11 bits), the IDs as UINT (docs/passes.md).
    for (const PassLayer& layer : passes.layers) {
      const std::span<const std::string_view> names = pass_channels(layer.pass);
      const bool integer = is_integer_pass(layer.pass);
      const auto components = static_cast<std::size_t>(layer.components);
      char* base = integer ? const_cast<char*>(reinterpret_cast<const char*>(layer.ids.data()))
                           : const_cast<char*>(reinterpret_cast<const char*>(layer.values.data()));
      const std::size_t x_stride = components * (integer ? sizeof(std::uint32_t) : sizeof(float));
      const std::size_t y_stride = x_stride * static_cast<std::size_t>(width);
      for (std::size_t c = 0; c < names.size(); ++c) {
        const std::string channel(names[c]);
        header.channels().insert(channel, Imf::Channel(integer ? Imf::UINT : Imf::FLOAT));
        frame.insert(channel, Imf::Slice(integer ? Imf::UINT : Imf::FLOAT, base + c * 4, x_stride, y_stride));
      }
    }

    Imf::OutputFile output(file.c_str(), header);
    output.setFrameBuffer(frame);
    output.writePixels(height);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& error) {
    // OpenEXR's message names the file it was given, the temporary.
    throw OutputError(name, "cannot write EXR: " + message_naming_output(error.what(), file));
  }
}

Image read_exr(const fs::path& file, ImageFileInfo* info) {
  try {
    return read_exr_pixels(file, info);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& error) {
    throw InputError(file.string(), "", fmt::format("cannot read EXR: {}", error.what()));
  }
}

std::map<std::string, std::string> read_exr_metadata(const fs::path& file) {
  check_exr_header(file);
  try {
    Imf::InputFile input(file.c_str());
    std::map<std::string, std::string> metadata;
    for (auto it = input.header().begin(); it != input.header().end(); ++it) {
      if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
        metadata[it.name()] = text->value();
    }
    return metadata;
  } catch (const std::exception& error) {
    throw InputError(file.string(), "", fmt::format("cannot read EXR: {}", error.what()));
  }
}

}  // namespace glint::image_io_detail
