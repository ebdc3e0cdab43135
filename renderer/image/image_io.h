#pragma once
// Image I/O, the only place glint reads or writes image files. PNG and EXR are written through libpng
// and OpenEXR directly (the hot path); textures and other formats go through OpenImageIO, which lives in a module
// of its own (libglint_oiio.so) loaded on first use behind this same interface (docs/dev/architecture.md, "image":
// Debian's libOpenImageIO costs ~200 ms and 128 MiB to load).
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>

#include "renderer/image/image.h"
#include "renderer/image/image_file.h"
#include "renderer/image/pass_layers.h"
#include "renderer/image/streamed_png.h"

namespace glint {

// The format an output path asks for, by extension (case-insensitive); UsageError for one glint cannot write.
ImageFormat output_format(const std::filesystem::path& path);

// Writes `image` to `file` (the exact path; atomicity is AtomicOutputs' job). Throws OutputError, naming
// the file (the final path when `file` is an AtomicOutputs temporary), when it cannot be written or when the
// image holds a NaN or infinite value (checked before the file is opened); UsageError for an option the
// format cannot honour (bit depth other than 8/16, alpha in a JPEG).
void write_image(const Image& image, const std::filesystem::path& file, ImageFormat format,
                 const EncodeOptions& options);

// write_image, an EXR holding the layers of `passes` too, where they are given (docs/passes.md, "Files").
void write_image(const Image& image, const std::filesystem::path& file, ImageFormat format,
                 const EncodeOptions& options, StreamedPngData* made_while_drawn, const FramePasses* passes);
// One pass of `passes` as a file of its own, with the options' metadata: an EXR (float32; the IDs UINT), or a 16-bit
// grey PNG of an ID pass (OutputError for an ID above 65535) or of a depth or distance pass over
// options.depth_range (which must be set).
void write_pass_image(const FramePasses& passes, PassKind pass, const std::filesystem::path& file, ImageFormat format,
                      const EncodeOptions& options);

// write_image, taking a PNG's image data from `made_while_drawn` where it serves the image and the options.
void write_image(const Image& image, const std::filesystem::path& file, ImageFormat format,
                 const EncodeOptions& options, StreamedPngData* made_while_drawn);

// Reads any image into linear float RGBA: PNG/JPEG colour is decoded from sRGB (16-bit PNG too), EXR is
// taken as linear; a missing alpha channel reads as 1. Throws InputError naming the file. The format is
// told by the file's first bytes, not its name; a PNG with a gAMA chunk and no sRGB/iCCP chunk is decoded
// with that gamma (so --transfer gamma output reads back as written).
Image read_image(const std::filesystem::path& file);

Image read_image(const std::filesystem::path& file, ImageFileInfo* info);

// The metadata `write_image` stored (PNG text chunks, EXR string attributes, OpenImageIO string attributes),
// for `glint info` and the golden manifest. Throws InputError naming the file.
std::map<std::string, std::string> read_image_metadata(const std::filesystem::path& file);

// The bytes of an image file, for content keys. InputError naming the file: "cannot read: REASON" (a missing file,
// a folder, a FIFO or a device, a read error).
std::string read_image_file_bytes(const std::filesystem::path& file);

// Reads a texture file (PNG, JPEG, WebP, anything OpenImageIO reads) as 8-bit sRGB-encoded RGBA with straight
// alpha, top row first. Throws InputError naming the file.
// A texture of more than `max_pixels` pixels is refused from its header, before any pixel memory is allocated
// (--max-texture-pixels).
Rgba8Image read_texture_rgba8(const std::filesystem::path& file, long long max_pixels = max_texture_pixels);
// The same for the bytes of a file read already (a scene's texture, read once beneath its folder); `named_as` is the
// file they came from, for messages and, for formats OpenImageIO reads, the extension that picks its reader.
Rgba8Image read_texture_rgba8(std::span<const unsigned char> bytes, const std::filesystem::path& named_as,
                              long long max_pixels = max_texture_pixels);

// The same for an encoded image held in memory (a glTF data: URI or bufferView image). `mime_type` is
// "image/png", "image/jpeg" or "image/webp"; an empty one is told from the first bytes. Throws InputError with an empty
// file and path and a message beginning "cannot decode image: ", for the caller to name the texture.
Rgba8Image read_texture_rgba8_from_memory(std::span<const unsigned char> bytes, std::string_view mime_type,
                                          long long max_pixels = max_texture_pixels);

// A heat map: each of `values` (width * height, top row first, in [0,1]) through one of OpenImageIO's colour
// maps, as a linear Image whose 8-bit PNG shows the map's own (sRGB) colours. UsageError for an unknown name.
Image color_map_image(std::span<const float> values, int width, int height, const std::string& map_name);

// Whether this process has loaded OpenImageIO (libglint_oiio.so) so far: reported by `--json`, so that a test can
// check that a render which needs no OpenImageIO never pays for it.
bool openimageio_loaded();
// The file the OpenImageIO module was loaded from, or empty when it was not.
std::string openimageio_module_path();

// The colour map names color_map_image accepts.
std::span<const std::string_view> color_map_names();

}  // namespace glint
