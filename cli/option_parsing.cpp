#include "cli/option_parsing.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "renderer/errors.h"

namespace glint::cli {

std::vector<double> parse_numbers(const std::string& option, const std::string& text, std::size_t min_count,
                                  std::size_t max_count) {
  std::vector<double> numbers;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double value = 0;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (item.empty() || error != std::errc() || end != item.data() + item.size() || !std::isfinite(value)) {
      throw UsageError(fmt::format("{}: '{}' is not a finite number", option, item));
    }
    numbers.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (numbers.size() < min_count || numbers.size() > max_count) {
    throw UsageError(min_count == max_count
                         ? fmt::format("{}: expected {} comma-separated numbers, got {}", option, min_count, numbers.size())
                         : fmt::format("{}: expected {} to {} comma-separated numbers, got {}", option, min_count,
                                       max_count, numbers.size()));
  }
  return numbers;
}

glm::dvec3 parse_vec3(const std::string& option, const std::string& text) {
  const std::vector<double> v = parse_numbers(option, text, 3, 3);
  return {v[0], v[1], v[2]};
}

}  // namespace glint::cli
