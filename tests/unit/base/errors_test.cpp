// How errors show what they quote (docs/robustness.md, "Bad and hostile files"): long values cut between UTF-8
// characters with their length, every part of an error bounded, and the bytes of stderr lines made valid UTF-8.
#include "renderer/base/errors.h"

#include <gtest/gtest.h>

#include <string>

namespace glint {
namespace {

TEST(ShortenedForMessage, ShortTextIsWholeAndLongTextKeepsItsEndsAndLength) {
  EXPECT_EQ(shortened_for_message("scene.json"), "scene.json");
  const std::string exact(160, 'a');
  EXPECT_EQ(shortened_for_message(exact), exact);
  const std::string long_text = std::string(100, 'a') + std::string(100, 'b');
  EXPECT_EQ(shortened_for_message(long_text), std::string(80, 'a') + "\u2026[200 bytes]\u2026" + std::string(80, 'b'));
  EXPECT_EQ(shortened_for_message(long_text, 10), "aaaaa\u2026[200 bytes]\u2026bbbbb");
}

TEST(ShortenedForMessage, NoCharacterIsCutInTwo) {
  // "é" is two bytes; put one across each cut.
  const std::string text = std::string(79, 'a') + "é" + std::string(100, 'x') + "é" + std::string(79, 'b');
  const std::string shown = shortened_for_message(text);
  EXPECT_EQ(shown, std::string(79, 'a') + "\u2026[262 bytes]\u2026" + std::string(79, 'b'));
  EXPECT_EQ(valid_utf8_for_message(shown), shown);
}

TEST(ShortenedForMessage, EveryPartOfAnErrorIsBounded) {
  const std::string huge(1'000'000, 'k');
  const InputError error(huge, "/materials/" + huge, "unknown key " + quoted_for_message(huge));
  EXPECT_LE(error.file().size(), 4200u);
  EXPECT_LE(error.path().size(), 4200u);
  EXPECT_LT(std::string(error.what()).size(), 9000u);
  EXPECT_NE(error.file().find("[1000000 bytes]"), std::string::npos);
  EXPECT_NE(error.path().find("[1000011 bytes]"), std::string::npos);
  EXPECT_EQ(error.message(),
            "unknown key '" + std::string(80, 'k') + "\u2026[1000000 bytes]\u2026" + std::string(80, 'k') + "'");
}

TEST(ValidUtf8ForMessage, BadBytesBecomeReplacementCharactersAndGoodOnesStay) {
  EXPECT_EQ(valid_utf8_for_message("plain"), "plain");
  EXPECT_EQ(valid_utf8_for_message("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"), "café € 😀");
  EXPECT_EQ(valid_utf8_for_message("bad\xff\xfe.json"), "bad\uFFFD\uFFFD.json");
  EXPECT_EQ(valid_utf8_for_message("latin1 caf\xe9"), "latin1 caf\uFFFD");            // a lead byte with no tail
  EXPECT_EQ(valid_utf8_for_message("\xc0\x80"), "\uFFFD\uFFFD");                      // overlong NUL
  EXPECT_EQ(valid_utf8_for_message("\xed\xa0\x80"), "\uFFFD\uFFFD\uFFFD");            // a surrogate
  EXPECT_EQ(valid_utf8_for_message("\xf4\x90\x80\x80"), "\uFFFD\uFFFD\uFFFD\uFFFD");  // above U+10FFFF
  EXPECT_EQ(valid_utf8_for_message("end\xe2\x82"), "end\uFFFD\uFFFD");                // cut short
}

}  // namespace
}  // namespace glint
