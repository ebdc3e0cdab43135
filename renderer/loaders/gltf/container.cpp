#include "renderer/loaders/gltf/container.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>

#include "renderer/base/errors.h"
#include "renderer/base/file_confinement.h"

namespace glint {
namespace {

constexpr std::uint32_t glb_magic = 0x46546C67;       // "glTF"
constexpr std::uint32_t glb_json_chunk = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t glb_bin_chunk = 0x004E4942;   // "BIN\0"
constexpr std::size_t glb_header_size = 12;
constexpr std::size_t glb_chunk_header_size = 8;

std::uint32_t little_endian_u32(std::span<const unsigned char> bytes, std::size_t offset) {
  return static_cast<std::uint32_t>(bytes[offset]) | static_cast<std::uint32_t>(bytes[offset + 1]) << 8 |
         static_cast<std::uint32_t>(bytes[offset + 2]) << 16 | static_cast<std::uint32_t>(bytes[offset + 3]) << 24;
}

std::uint32_t big_endian_u32(std::span<const unsigned char> bytes, std::size_t offset) {
  return static_cast<std::uint32_t>(bytes[offset]) << 24 | static_cast<std::uint32_t>(bytes[offset + 1]) << 16 |
         static_cast<std::uint32_t>(bytes[offset + 2]) << 8 | static_cast<std::uint32_t>(bytes[offset + 3]);
}

bool starts_with_glb_magic(std::span<const unsigned char> bytes) {
  return bytes.size() >= 4 && little_endian_u32(bytes, 0) == glb_magic;
}

GltfContainer split_glb(std::span<const unsigned char> bytes, const std::string& file) {
  const auto fail = [&file](const std::string& message) -> InputError { return InputError(file, "", message); };
  if (bytes.size() < glb_header_size) throw fail("GLB: unexpected end of header");
  if (little_endian_u32(bytes, 0) != glb_magic) {
    throw fail(fmt::format("GLB: invalid magic 0x{:08x} (expected \"glTF\")", little_endian_u32(bytes, 0)));
  }
  const std::uint32_t version = little_endian_u32(bytes, 4);
  if (version != 2) throw fail(fmt::format("GLB: unsupported container version {} (expected 2)", version));
  const std::uint32_t declared = little_endian_u32(bytes, 8);
  if (declared < glb_header_size + glb_chunk_header_size) {
    throw fail(fmt::format("GLB: declared length {} is too small for a JSON chunk", declared));
  }
  if (declared != bytes.size()) {
    throw fail(fmt::format("GLB: declared length {} does not match the file's {} bytes", declared, bytes.size()));
  }
  GltfContainer container;
  container.binary = true;
  std::size_t offset = glb_header_size;
  for (int chunk = 0; offset < bytes.size(); ++chunk) {
    if (bytes.size() - offset < glb_chunk_header_size) throw fail("GLB: unexpected end of chunk header");
    const std::uint32_t length = little_endian_u32(bytes, offset);
    const std::uint32_t type = little_endian_u32(bytes, offset + 4);
    offset += glb_chunk_header_size;
    if (length > bytes.size() - offset) {
      throw fail(
          fmt::format("GLB: chunk {} (0x{:08x}) of {} bytes runs past the end of the file", chunk, type, length));
    }
    const auto data = bytes.subspan(offset, length);
    if (chunk == 0) {
      if (type != glb_json_chunk) throw fail("GLB: the first chunk must be the JSON chunk");
      container.json_text.assign(data.begin(), data.end());
      // The specification pads the chunk to four bytes with spaces; some writers pad with NULs, which JSON text
      // may not hold (strict_json.h), so up to three of them at the chunk's end are taken for that padding.
      for (int pad = 0; pad < 3 && !container.json_text.empty() && container.json_text.back() == '\0'; ++pad)
        container.json_text.pop_back();
    } else if (chunk == 1 && type == glb_bin_chunk) {
      container.binary_chunk = data;
    } else if (type == glb_json_chunk || type == glb_bin_chunk) {
      throw fail(fmt::format("GLB: unexpected second {} chunk", type == glb_json_chunk ? "JSON" : "BIN"));
    }  // chunks of other types are skipped, as the specification says
    offset += length;
    offset += (4 - offset % 4) % 4;  // chunks are padded to four bytes
  }
  if (container.json_text.empty()) throw fail("GLB: the JSON chunk is empty");
  return container;
}

bool has_uri_scheme(std::string_view uri) {
  // RFC 3986: scheme = ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":". One letter is a Windows drive.
  const std::size_t colon = uri.find(':');
  if (colon == std::string_view::npos || colon == 0) return false;
  if (!std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
  return std::all_of(uri.begin(), uri.begin() + static_cast<std::ptrdiff_t>(colon), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
  });
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<std::vector<unsigned char>> decode_base64(std::string_view text) {
  std::vector<unsigned char> out;
  out.reserve(text.size() / 4 * 3);
  std::uint32_t accumulator = 0;
  int bits = 0;
  std::size_t padding = 0;
  for (char c : text) {
    int value;
    if (c >= 'A' && c <= 'Z') {
      value = c - 'A';
    } else if (c >= 'a' && c <= 'z') {
      value = c - 'a' + 26;
    } else if (c >= '0' && c <= '9') {
      value = c - '0' + 52;
    } else if (c == '+' || c == '-') {
      value = 62;
    } else if (c == '/' || c == '_') {
      value = 63;
    } else if (c == '=') {
      ++padding;
      continue;
    } else {
      return std::nullopt;
    }
    if (padding > 0) return std::nullopt;  // data after padding
    accumulator = (accumulator << 6) | static_cast<std::uint32_t>(value);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((accumulator >> bits) & 0xFF));
    }
  }
  if (padding > 2 || bits >= 6) return std::nullopt;
  return out;
}

}  // namespace

GltfContainer read_gltf_container(std::span<const unsigned char> bytes, const std::string& file) {
  if (starts_with_glb_magic(bytes) || file.ends_with(".glb") || file.ends_with(".GLB")) return split_glb(bytes, file);
  if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) {
    throw InputError(file, "", "invalid JSON: the file starts with a UTF-8 byte-order mark, which glTF forbids");
  }
  GltfContainer container;
  container.json_text.assign(bytes.begin(), bytes.end());
  return container;
}

std::string percent_decode(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%' && i + 2 < text.size()) {
      const int high = hex_value(text[i + 1]);
      const int low = hex_value(text[i + 2]);
      if (high >= 0 && low >= 0) {
        out += static_cast<char>(high * 16 + low);
        i += 2;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

std::filesystem::path resolve_gltf_uri(std::string_view uri, const std::filesystem::path& base_dir, bool allow_external,
                                       const std::string& file, const std::string& pointer, const FileSource& files) {
  namespace fs = std::filesystem;
  const std::string decoded = percent_decode(uri);
  const auto refuse = [&](const std::string& why) -> InputError {
    return InputError(file, pointer, fmt::format("URI {} {}", quoted_for_message(uri), why),
                      "pass --allow-external to let a scene read files outside its folder");
  };
  if (decoded.empty()) throw InputError(file, pointer, "empty URI");
  refuse_nul(decoded, file, pointer);  // before the scheme checks, which do not confine
  if (has_uri_scheme(decoded)) {
    if (!allow_external) throw refuse("has a scheme; only relative paths and data: URIs are read");
    if (decoded.starts_with("file:")) {
      const std::optional<fs::path> local = file_url_path(decoded);
      if (!local)
        throw InputError(
            file, pointer,
            fmt::format("URI {} is not a file: URL of this machine (file:///PATH)", quoted_for_message(uri)));
      return *local;
    }
    throw InputError(file, pointer, fmt::format("URI {}: only files can be read, not URLs", quoted_for_message(uri)));
  }
  fs::path relative(decoded);
  if (relative.is_absolute() || decoded.starts_with('/') || decoded.starts_with('\\')) {
    if (!allow_external) throw refuse("is an absolute path");
    return relative;
  }
  const fs::path base = base_dir.empty() ? fs::path(".") : base_dir;
  fs::path joined = (base / relative).lexically_normal();
  if (allow_external) return joined;
  const fs::path lexical = relative.lexically_normal();
  if (!lexical.empty() && *lexical.begin() == "..") throw refuse("leaves the scene's folder");
  // A symbolic link inside the folder may still point outside it.
  if (!lies_inside(joined, base, files)) throw refuse("resolves to a file outside the scene's folder");
  return joined;
}

bool is_data_uri(std::string_view uri) {
  return uri.starts_with("data:");
}

std::optional<DataUri> decode_data_uri(std::string_view uri) {
  if (!is_data_uri(uri)) return std::nullopt;
  const std::size_t comma = uri.find(',');
  if (comma == std::string_view::npos) return std::nullopt;
  std::string_view header = uri.substr(5, comma - 5);
  const std::string_view payload = uri.substr(comma + 1);
  DataUri result;
  bool base64 = false;
  if (header.ends_with(";base64")) {
    base64 = true;
    header.remove_suffix(7);
  }
  // The media type may carry parameters ("text/plain;charset=..."), but never an empty one (";;").
  if (header.find(";;") != std::string_view::npos || header.ends_with(';')) return std::nullopt;
  result.media_type = std::string(header.substr(0, header.find(';')));
  if (base64) {
    auto bytes = decode_base64(payload);
    if (!bytes) return std::nullopt;
    result.bytes = std::move(*bytes);
  } else {
    const std::string text = percent_decode(payload);
    result.bytes.assign(text.begin(), text.end());
  }
  return result;
}

namespace {

// A WebP file (RFC 9649): "RIFF", the size of what follows, "WEBP", then a VP8 (lossy), VP8L (lossless) or VP8X
// (extended) chunk, each of which holds the canvas size in its first bytes.
std::optional<ImageHeader> identify_webp(std::span<const unsigned char> bytes, std::string& problem,
                                         std::size_t total_size) {
  const std::size_t riff_size = std::size_t{little_endian_u32(bytes, 4)} + 8;
  if (riff_size > total_size) {
    problem = fmt::format("WebP RIFF size {} runs past the end of the stream ({} bytes)", riff_size, total_size);
    return std::nullopt;
  }
  if (bytes.size() < 30) {
    problem = "truncated WebP header";
    return std::nullopt;
  }
  const std::string_view chunk(reinterpret_cast<const char*>(bytes.data() + 12), 4);
  const auto u24 = [&](std::size_t offset) {
    return static_cast<int>(bytes[offset]) | static_cast<int>(bytes[offset + 1]) << 8 |
           static_cast<int>(bytes[offset + 2]) << 16;
  };
  ImageHeader header{"image/webp", 0, 0};
  if (chunk == "VP8X") {
    header.width = u24(24) + 1;
    header.height = u24(27) + 1;
  } else if (chunk == "VP8L") {
    if (bytes[20] != 0x2F) {
      problem = "WebP lossless stream has no signature";
      return std::nullopt;
    }
    const std::uint32_t bits = little_endian_u32(bytes, 21);
    header.width = static_cast<int>(bits & 0x3FFF) + 1;
    header.height = static_cast<int>((bits >> 14) & 0x3FFF) + 1;
  } else if (chunk == "VP8 ") {
    if (bytes[23] != 0x9D || bytes[24] != 0x01 || bytes[25] != 0x2A) {
      problem = "WebP lossy stream has no key frame start code";
      return std::nullopt;
    }
    header.width = (static_cast<int>(bytes[26]) | static_cast<int>(bytes[27]) << 8) & 0x3FFF;
    header.height = (static_cast<int>(bytes[28]) | static_cast<int>(bytes[29]) << 8) & 0x3FFF;
  } else {
    problem = fmt::format("WebP stream starts with an unknown chunk '{}'", chunk);
    return std::nullopt;
  }
  if (header.width == 0 || header.height == 0) {
    problem = "WebP image has zero size";
    return std::nullopt;
  }
  return header;
}

}  // namespace

std::optional<ImageHeader> identify_image(std::span<const unsigned char> bytes, std::string& problem,
                                          std::size_t total_size) {
  total_size = std::max(total_size, bytes.size());
  static constexpr std::array<unsigned char, 8> png_signature{0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (bytes.size() >= 8 && std::equal(png_signature.begin(), png_signature.end(), bytes.begin())) {
    // Walk the chunks (length, type, data, CRC) to IEND without inflating anything.
    std::size_t offset = 8;
    ImageHeader header{"image/png", 0, 0};
    bool seen_header = false, seen_data = false;
    while (true) {
      if (bytes.size() - offset < 12) {
        // Beyond what was read of a longer stream: trust the rest once the header and data have begun.
        if (total_size - offset >= 12 && seen_header && seen_data) return header;
        problem = "unexpected end of PNG stream";
        return std::nullopt;
      }
      const std::uint32_t length = big_endian_u32(bytes, offset);
      const std::string_view type(reinterpret_cast<const char*>(bytes.data() + offset + 4), 4);
      if (length > total_size - offset - 12) {
        problem = fmt::format("PNG chunk '{}' of {} bytes runs past the end of the stream", type, length);
        return std::nullopt;
      }
      if (!seen_header) {
        if (type != "IHDR" || length != 13) {
          problem = "PNG stream does not start with an IHDR chunk";
          return std::nullopt;
        }
        header.width = static_cast<int>(std::min<std::uint32_t>(big_endian_u32(bytes, offset + 8), 0x7FFFFFFF));
        header.height = static_cast<int>(std::min<std::uint32_t>(big_endian_u32(bytes, offset + 12), 0x7FFFFFFF));
        seen_header = true;
      }
      if (type == "IDAT") seen_data = true;
      if (type == "IEND") break;
      offset += 12 + static_cast<std::size_t>(length);
      if (offset > bytes.size()) {
        if (seen_header && seen_data) return header;  // the rest lies beyond what was read
        problem = "PNG stream has no image data in its first chunks";
        return std::nullopt;
      }
    }
    if (!seen_data || header.width == 0 || header.height == 0) {
      problem = "PNG stream has no image data";
      return std::nullopt;
    }
    return header;
  }
  if (bytes.size() >= 2 && bytes[0] == 0xFF && bytes[1] == 0xD8) {
    // Walk the marker segments to the first start-of-frame, which holds the size.
    std::size_t offset = 2;
    while (true) {
      if (bytes.size() - offset < 4) {
        problem = "unexpected end of JPEG stream";
        return std::nullopt;
      }
      if (bytes[offset] != 0xFF) {
        problem = fmt::format("invalid JPEG marker at byte {}", offset);
        return std::nullopt;
      }
      const unsigned marker = bytes[offset + 1];
      if (marker == 0xFF) {  // fill byte
        ++offset;
        continue;
      }
      const std::size_t length = static_cast<std::size_t>(bytes[offset + 2]) << 8 | bytes[offset + 3];
      if (length < 2 || length > bytes.size() - offset - 2) {
        problem = fmt::format("invalid JPEG marker segment length {} at byte {}", length, offset);
        return std::nullopt;
      }
      const bool start_of_frame =
          marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
      if (start_of_frame) {
        if (length < 8) {
          problem = "JPEG frame header too short";
          return std::nullopt;
        }
        ImageHeader header{"image/jpeg", static_cast<int>(bytes[offset + 7]) << 8 | bytes[offset + 8],
                           static_cast<int>(bytes[offset + 5]) << 8 | bytes[offset + 6]};
        if (header.width == 0 || header.height == 0) {
          problem = "JPEG frame has zero size";
          return std::nullopt;
        }
        return header;
      }
      if (marker == 0xDA || marker == 0xD9) {
        problem = "JPEG stream has no frame header before its data";
        return std::nullopt;
      }
      offset += 2 + length;
    }
  }
  if (bytes.size() >= 12 && std::string_view(reinterpret_cast<const char*>(bytes.data()), 4) == "RIFF" &&
      std::string_view(reinterpret_cast<const char*>(bytes.data() + 8), 4) == "WEBP") {
    return identify_webp(bytes, problem, total_size);
  }
  problem = "not a PNG, JPEG or WebP image";
  return std::nullopt;
}

std::optional<ImageHeader> identify_image_file(const std::filesystem::path& file, std::string& problem,
                                               const FileSource& files) {
  constexpr std::size_t prefix = std::size_t{64} * 1024;
  const std::optional<std::uintmax_t> size = files.regular_file_size(file);
  if (!size) {
    problem = "cannot read the image file";
    return std::nullopt;
  }
  try {
    std::vector<unsigned char> bytes = files.read(file, file.string(), prefix);
    auto header = identify_image(bytes, problem, static_cast<std::size_t>(*size));
    if (!header && *size > prefix) {
      // Large segments (JPEG) or chunks (PNG) before the frame header or the image data: read it all.
      bytes = files.read(file, file.string());
      header = identify_image(bytes, problem);
    }
    return header;
  } catch (const InputError&) {
    problem = "cannot read the image file";
    return std::nullopt;
  }
}

}  // namespace glint
