#include "renderer/base/strict_json.h"

#include <cstring>

namespace glint {
namespace strict_json {
namespace {

// RFC 6901: '~' and '/' inside a reference token are written "~0" and "~1".
std::string escape_token(std::string_view token) {
  std::string out;
  for (char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string child(const std::string& pointer, std::string_view key) {
  // A key of megabytes would make every message about its value that long (errors.h, shortened_for_message).
  return pointer + "/" + escape_token(shortened_for_message(key));
}
std::string child(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::string:
      return fmt::format("the string {}", json_text(shortened_for_message(value.get_ref<const std::string&>())));
    case json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case json::value_t::null:
      return "null";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return fmt::format("the number {}", value.dump());
    default:
      return "a value of an unexpected kind";
  }
}

}  // namespace strict_json

namespace {

using nlohmann::json;
using strict_json::child;

std::pair<std::size_t, std::size_t> line_and_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, offset - line_start + 1};
}

// ---------------------------------------------------------------------------------------------------------
// Strict JSON parsing: a SAX handler that builds the document like nlohmann's own DOM builder, but refuses
// duplicate keys (nlohmann keeps the last one silently) and knows the pointer of the value being parsed, so
// that a number overflowing double names its place.

class StrictDocumentBuilder {
 public:
  StrictDocumentBuilder(std::string_view text, const std::string& display_name, std::string_view streamed_key = {},
                        const ElementSink* sink = nullptr)
      : text_(text), name_(display_name), streamed_key_(streamed_key), sink_(sink) {}

  bool null() { return add_scalar(json(nullptr)); }
  bool boolean(bool value) { return add_scalar(json(value)); }
  bool number_integer(json::number_integer_t value) { return add_scalar(json(value)); }
  bool number_unsigned(json::number_unsigned_t value) { return add_scalar(json(value)); }
  bool number_float(json::number_float_t value, const json::string_t& /*literal*/) { return add_scalar(json(value)); }
  bool string(json::string_t& value) { return add_scalar(json(std::move(value))); }
  bool binary(json::binary_t& value) { return add_scalar(json(std::move(value))); }

  bool start_object(std::size_t /*size*/) {
    levels_.push_back({add(json::object()), {}});
    return true;
  }
  bool key(json::string_t& key) {
    Level& level = levels_.back();
    level.key = key;
    if (level.container->contains(key)) {
      throw InputError(name_, pointer_to_next_value(), "duplicate key (each key may appear once in an object)");
    }
    return true;
  }
  bool end_object() {
    levels_.pop_back();
    hand_over_if_streamed();
    return true;
  }
  bool start_array(std::size_t /*size*/) {
    levels_.push_back({add(json::array()), {}});
    return true;
  }
  bool end_array() {
    levels_.pop_back();
    hand_over_if_streamed();
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token, const json::exception& error) {
    // position counts the characters read, so the offending character is the one before it.
    const auto [line, column] = line_and_column(text_, position == 0 ? 0 : position - 1);
    if (dynamic_cast<const json::out_of_range*>(&error) != nullptr) {
      const std::size_t token_column = column + 1 > last_token.size() ? column + 1 - last_token.size() : column;
      throw InputError(name_, pointer_to_next_value(),
                       fmt::format("number {} is out of range (line {}, column {})", last_token, line, token_column));
    }
    // nlohmann's text is "[json.exception.parse_error.101] parse error at line L, column C: <what>"; the
    // line and column are recomputed above, so keep only <what>.
    std::string what = error.what();
    if (const auto column_at = what.find("column "); column_at != std::string::npos) {
      if (const auto colon = what.find(": ", column_at); colon != std::string::npos) what = what.substr(colon + 2);
    }
    throw InputError(name_, "", fmt::format("invalid JSON at line {}, column {}: {}", line, column, what));
  }

  json take() { return std::move(root_); }

 private:
  struct Level {
    json* container;
    std::string key;  // objects: the key whose value is being parsed
  };

  bool add_scalar(json&& value) {
    add(std::move(value));
    hand_over_if_streamed();
    return true;
  }

  // Whether the innermost open container is the streamed array: the document's object, at streamed_key_.
  bool filling_streamed_array() const { return levels_.size() == 2 && filling_streamed_array_at(1); }
  // Whether the open container at `level` (of those open) is the streamed array.
  bool filling_streamed_array_at(std::size_t level) const {
    return sink_ != nullptr && level == 1 && levels_.size() > 1 && levels_[0].container->is_object() &&
           levels_[0].key == streamed_key_ && levels_[1].container->is_array();
  }

  // A value just completed as the streamed array's element goes to the sink and leaves the array, which so never
  // holds more than the element being parsed; streamed_ counts those gone, for the pointers of later ones.
  void hand_over_if_streamed() {
    if (!filling_streamed_array()) return;
    json& array = *levels_[1].container;
    (*sink_)(streamed_, array.back());
    array.erase(array.size() - 1);
    ++streamed_;
  }

  // Returns the new value's place so containers can be filled in place, as nlohmann's DOM parser does.
  json* add(json&& value) {
    if (levels_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Level& level = levels_.back();
    if (level.container->is_array()) {
      level.container->push_back(std::move(value));
      return &level.container->back();
    }
    json& slot = (*level.container)[level.key];
    slot = std::move(value);
    return &slot;
  }

  std::string pointer_to_next_value() const {
    std::string pointer;
    for (std::size_t i = 0; i < levels_.size(); ++i) {
      const Level& level = levels_[i];
      if (level.container->is_object()) {
        pointer = child(pointer, level.key);
      } else {
        // An enclosing array already holds the container being filled (its last element); the innermost
        // array is about to receive its next element.
        const std::size_t size = level.container->size() + (i == 1 && filling_streamed_array_at(i) ? streamed_ : 0);
        pointer = child(pointer, i + 1 < levels_.size() ? size - 1 : size);
      }
    }
    return pointer;
  }

  std::string_view text_;
  const std::string& name_;
  std::string_view streamed_key_;
  const ElementSink* sink_ = nullptr;
  std::size_t streamed_ = 0;  // elements handed to the sink
  json root_;
  std::vector<Level> levels_;
};

}  // namespace

std::string json_text(const nlohmann::json& value, int indent) {
  return value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

void refuse_long_tokens(std::string_view text, const std::string& display_name, std::size_t max_bytes,
                        std::string_view tokens_are) {
  const auto refuse = [&](std::string_view kind, std::size_t length, std::size_t at) {
    const auto [line, column] = line_and_column(text, at);
    throw InputError(display_name, "",
                     fmt::format("{} of {} bytes at line {}, column {}: {} at most {} bytes", kind, length, line,
                                 column, tokens_are, max_bytes));
  };
  const auto next_quote = [text](std::size_t from) -> std::size_t {
    if (from >= text.size()) return text.size();
    const void* found = std::memchr(text.data() + from, '"', text.size() - from);
    return found == nullptr ? text.size() : static_cast<std::size_t>(static_cast<const char*>(found) - text.data());
  };
  // Between strings: the runs of characters a number is written with.
  const auto number_character = [](char c) {
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
  };
  const auto check_numbers = [&](std::size_t from, std::size_t to) {
    std::size_t run = 0;
    for (std::size_t i = from; i < to; ++i) {
      run = number_character(text[i]) ? run + 1 : 0;
      if (run > max_bytes) {
        std::size_t end = i;
        while (end < to && number_character(text[end])) ++end;
        refuse("a number", end - (i + 1 - run), i + 1 - run);
      }
    }
  };
  // Outside strings a quote opens one; inside, the next quote not escaped (after an even run of backslashes)
  // closes it. Text that is not JSON is the parser's to refuse: here an unclosed string runs to the end.
  std::size_t outside_from = 0;
  for (std::size_t open = next_quote(0);;) {
    check_numbers(outside_from, open);
    if (open >= text.size()) return;
    std::size_t close = next_quote(open + 1);
    while (close < text.size()) {
      std::size_t backslashes = 0;
      while (close - backslashes - 1 > open && text[close - backslashes - 1] == '\\') ++backslashes;
      if (backslashes % 2 == 0) break;
      close = next_quote(close + 1);
    }
    if (close - open - 1 > max_bytes) refuse("a string", close - open - 1, open);
    outside_from = close + 1;
    open = next_quote(close + 1);
  }
}

nlohmann::json parse_json_strictly(std::string_view text, const std::string& display_name,
                                   const StrictJsonOptions& options) {
  // nlohmann's reader ends the input at a NUL byte, so "{}\0garbage" would pass as "{}". JSON text holds no NUL
  // anywhere (in a string it must be written \u0000).
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
    const auto [line, column] = line_and_column(text, nul);
    throw InputError(display_name, "",
                     fmt::format("invalid JSON at line {}, column {}: a NUL byte (JSON text cannot hold one; "
                                 "in a string it is written \\u0000)",
                                 line, column));
  }
  // Only for what may be a document: text that starts otherwise is the parser's to refuse, at its first byte.
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (options.max_token_bytes > 0 && first != std::string_view::npos && (text[first] == '{' || text[first] == '[')) {
    refuse_long_tokens(text, display_name, options.max_token_bytes, options.tokens_are);
  }
  StrictDocumentBuilder builder(text, display_name, options.streamed_key, options.sink ? &options.sink : nullptr);
  // The builder throws on every error, so a parse that returns has succeeded.
  const bool parsed = json::sax_parse(text.begin(), text.end(), &builder, json::input_format_t::json,
                                      /*strict=*/true, /*ignore_comments=*/false);
  GLINT_CHECK(parsed);
  return builder.take();
}

}  // namespace glint
