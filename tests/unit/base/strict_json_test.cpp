// Strict JSON's refusals that nlohmann's reader alone does not make: a NUL byte ends its input early, so a document
// followed by a NUL and anything at all would pass (README, "Bad and hostile files").
#include "renderer/base/strict_json.h"

#include <gtest/gtest.h>

#include <string>

namespace glint {
namespace {

std::string parse_error(std::string_view text) {
  try {
    parse_json_strictly(text, "scene.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "parsed";
}

TEST(StrictJson, NothingButWhitespaceMayFollowTheDocument) {
  using namespace std::string_literals;
  EXPECT_EQ(parse_error("{\"a\": 1}\n  \t\r\n"), "parsed");
  EXPECT_EQ(parse_error("{\"a\": 1}\0{\"b\": 2}"s),
            "scene.json: invalid JSON at line 1, column 9: a NUL byte (JSON text cannot hold one; in a string it is "
            "written \\u0000)");
  EXPECT_EQ(parse_error("{\"a\":\n \"x\0y\"}"s).rfind("scene.json: invalid JSON at line 2, column 4: a NUL byte", 0),
            0u);
  EXPECT_EQ(parse_error("{\"a\": 1} {}").rfind("scene.json: invalid JSON at line 1, column 10: ", 0), 0u);
  // Written as an escape, a NUL is a character of the string.
  EXPECT_EQ(parse_json_strictly(R"({"a": "x\u0000y"})", "scene.json")["a"].get<std::string>(), "x\0y"s);
}

TEST(StrictJson, AMegabyteStringIsShownCutInMessages) {
  const std::string huge(1'000'000, 'q');
  EXPECT_EQ(strict_json::describe(nlohmann::json(huge)),
            "the string \"" + std::string(80, 'q') + "\u2026[1000000 bytes]\u2026" + std::string(80, 'q') + "\"");
  EXPECT_EQ(strict_json::child("/materials", huge).size(), std::string("/materials/").size() + 160 + 21);
}

}  // namespace
}  // namespace glint
