// Strict JSON's refusals that nlohmann's reader alone does not make: a NUL byte ends its input early, so a document
// followed by a NUL and anything at all would pass (docs/robustness.md, "Bad and hostile files").
#include "renderer/base/strict_json.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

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

// The top-level array at the streamed key goes to the sink element by element, each as soon as it is complete, and
// leaves the document; an array of that name anywhere else is the document's.
TEST(StrictJson, TheStreamedArraysElementsGoToTheSinkAndLeaveTheDocument) {
  std::vector<std::pair<std::size_t, nlohmann::json>> seen;
  StrictJsonOptions options;
  options.streamed_key = "instances";
  options.sink = [&seen](std::size_t index, nlohmann::json& element) { seen.emplace_back(index, std::move(element)); };
  const nlohmann::json doc = parse_json_strictly(
      R"({"a": {"instances": [1]}, "instances": [{"m": [1, {"instances": [2]}]}, 7, [3], "s"], "b": [4]})",
      "scene.json", options);
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen[0], std::pair(std::size_t{0}, nlohmann::json::parse(R"({"m": [1, {"instances": [2]}]})")));
  EXPECT_EQ(seen[1], std::pair(std::size_t{1}, nlohmann::json(7)));
  EXPECT_EQ(seen[2], std::pair(std::size_t{2}, nlohmann::json::parse("[3]")));
  EXPECT_EQ(seen[3], std::pair(std::size_t{3}, nlohmann::json("s")));
  EXPECT_EQ(doc, nlohmann::json::parse(R"({"a": {"instances": [1]}, "instances": [], "b": [4]})"));
}

// Streamed or not, a streamed element's duplicate key and out-of-range number are named by their pointers.
TEST(StrictJson, AStreamedElementsErrorsNameTheirPointers) {
  const auto error_of = [](std::string_view text) {
    try {
      StrictJsonOptions options;
      options.streamed_key = "instances";
      options.sink = [](std::size_t, nlohmann::json&) {};
      parse_json_strictly(text, "scene.json", options);
    } catch (const InputError& error) {
      return error.path() + ": " + error.message();
    }
    return std::string("parsed");
  };
  EXPECT_EQ(error_of(R"({"instances": [{}, {"mesh": "a", "mesh": "b"}]})"),
            "/instances/1/mesh: duplicate key (each key may appear once in an object)");
  EXPECT_EQ(error_of(R"({"instances": [{}, {}, {"translate": [0, 1e999]}]})")
                .rfind("/instances/2/translate/1: number 1e999 is out of range", 0),
            0u);
}

// Strings are measured as written, between their unescaped quotes, before any parsing: an escaped quote stays
// inside, an escaped backslash before a quote does not. Numbers are the runs of their characters between strings.
TEST(StrictJson, TokensLongerThanTheLimitAreRefusedBeforeParsing) {
  const auto refusal = [](std::string_view text, std::size_t limit) {
    try {
      refuse_long_tokens(text, "scene.json", limit, "names are");
    } catch (const InputError& error) {
      EXPECT_EQ(error.path(), "");
      return error.message();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal(R"({"abcd": "efgh"})", 4), "accepted");
  EXPECT_EQ(refusal("{\"abcd\":\n  \"efghi\"}", 4),
            "a string of 5 bytes at line 2, column 3: names are at most 4 bytes");
  EXPECT_EQ(refusal(R"({"a\"bc": 1})", 4), "a string of 5 bytes at line 1, column 2: names are at most 4 bytes");
  EXPECT_EQ(refusal(R"({"ab\\": "x\\\"y"})", 4), "a string of 6 bytes at line 1, column 10: names are at most 4 bytes");
  EXPECT_EQ(refusal(R"({"ab\\": "xyz"})", 4), "accepted");
  EXPECT_EQ(refusal(R"(["", "", "abcde)", 4), "a string of 5 bytes at line 1, column 10: names are at most 4 bytes")
      << "an unclosed string runs to the end";
  EXPECT_EQ(refusal(R"({"a": [1.5e3, -1234]})", 5), "accepted");
  EXPECT_EQ(refusal(R"({"a": [1.5e3, -12345], "b": "abcde"})", 5),
            "a number of 6 bytes at line 1, column 15: names are at most 5 bytes");
  EXPECT_EQ(refusal("[1234567", 5), "a number of 7 bytes at line 1, column 2: names are at most 5 bytes");
}

// Given a limit, the parse checks the tokens of what may be a document, after the NUL check; other text is the
// parser's to refuse.
TEST(StrictJson, TheTokenLimitAppliesToDocumentsOnly) {
  StrictJsonOptions options;
  options.max_token_bytes = 3;
  options.tokens_are = "names are";
  const auto error_of = [&options](std::string_view text) {
    try {
      parse_json_strictly(text, "scene.json", options);
    } catch (const InputError& error) {
      return error.message();
    }
    return std::string("parsed");
  };
  EXPECT_EQ(error_of(R"({"abc": 123})"), "parsed");
  EXPECT_EQ(error_of(R"( {"abcd": 1})"), "a string of 4 bytes at line 1, column 3: names are at most 3 bytes");
  EXPECT_EQ(error_of(R"(["a", 1234])"), "a number of 4 bytes at line 1, column 7: names are at most 3 bytes");
  EXPECT_EQ(error_of(R"(x"abcdefgh)").rfind("invalid JSON at line 1, column 1: ", 0), 0u);
}

TEST(StrictJson, AMegabyteStringIsShownCutInMessages) {
  const std::string huge(1'000'000, 'q');
  EXPECT_EQ(strict_json::describe(nlohmann::json(huge)),
            "the string \"" + std::string(80, 'q') + "\u2026[1000000 bytes]\u2026" + std::string(80, 'q') + "\"");
  EXPECT_EQ(strict_json::child("/materials", huge).size(), std::string("/materials/").size() + 160 + 21);
}

}  // namespace
}  // namespace glint
