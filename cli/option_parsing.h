#pragma once
// Parsers for the comma-separated vectors and enum names of the render options; each throws UsageError
// naming the option, so a bad value exits 2 with a message that says which flag and why.
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace glint::cli {

std::vector<double> parse_numbers(const std::string& option, const std::string& text, std::size_t min_count,
                                  std::size_t max_count);
glm::dvec3 parse_vec3(const std::string& option, const std::string& text);

}  // namespace glint::cli
