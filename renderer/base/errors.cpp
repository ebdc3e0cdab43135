#include "renderer/base/errors.h"

#include <cstdio>
#include <cstdlib>

namespace glint {
namespace {

constexpr std::size_t longest_part = 4096;

bool is_continuation(unsigned char byte) {
  return (byte & 0xC0) == 0x80;
}

// The length of the valid UTF-8 sequence at `at`, 0 when the bytes there are not one (RFC 3629: no overlong forms,
// no surrogates, nothing above U+10FFFF).
std::size_t utf8_sequence(std::string_view text, std::size_t at) {
  const auto lead = static_cast<unsigned char>(text[at]);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // the allowed range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return 0;
  }
  if (at + length > text.size()) return 0;
  const auto second = static_cast<unsigned char>(text[at + 1]);
  if (second < low || second > high) return 0;
  for (std::size_t i = 2; i < length; ++i) {
    if (!is_continuation(static_cast<unsigned char>(text[at + i]))) return 0;
  }
  return length;
}

std::string shortened_part(std::string text) {
  if (text.size() <= longest_part) return text;
  return shortened_for_message(text, longest_part);
}

std::string compose(const std::string& file, const std::string& path, const std::string& message) {
  std::string out;
  for (const std::string* part : {&file, &path}) {
    if (!part->empty()) out += *part + ": ";
  }
  return out + message;
}
}  // namespace

Error::Error(ExitCode code, std::string file, std::string path, std::string message, std::string hint)
    : Error(Shortened{}, code, shortened_part(std::move(file)), shortened_part(std::move(path)),
            shortened_part(std::move(message)), shortened_part(std::move(hint))) {}

// The base is built first, from the parameters, before they are moved into the members.
Error::Error(Shortened /*parts*/, ExitCode code, std::string file, std::string path, std::string message,
             std::string hint)
    : std::runtime_error(compose(file, path, message)),
      code_(code),
      file_(std::move(file)),
      path_(std::move(path)),
      message_(std::move(message)),
      hint_(std::move(hint)) {}

std::string shortened_for_message(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  const std::size_t keep = max_bytes / 2;
  std::size_t head = keep;  // back to a character's first byte, so no character is cut in two
  while (head > 0 && is_continuation(static_cast<unsigned char>(text[head]))) --head;
  std::size_t tail = text.size() - keep;
  while (tail < text.size() && is_continuation(static_cast<unsigned char>(text[tail]))) ++tail;
  return std::string(text.substr(0, head)) + "\u2026[" + std::to_string(text.size()) + " bytes]\u2026" +
         std::string(text.substr(tail));
}

std::string quoted_for_message(std::string_view value) {
  std::string out(1, '\'');
  out += shortened_for_message(value);
  out += '\'';
  return out;
}

std::string valid_utf8_for_message(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t at = 0; at < text.size();) {
    if (const std::size_t length = utf8_sequence(text, at)) {
      out.append(text.substr(at, length));
      at += length;
    } else {
      out += "\uFFFD";  // one for each byte that starts no valid sequence, as json_text does
      ++at;
    }
  }
  return out;
}

std::string message_with_file(const Error& error) {
  return error.file().empty() ? error.message() : error.file() + ": " + error.message();
}

void check_failed(const char* expression, const char* file, int line) {
  std::fprintf(stderr, "glint: internal error: check failed: %s at %s:%d\n", expression, file, line);
  std::abort();
}

}  // namespace glint
