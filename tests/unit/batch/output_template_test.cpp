#include "renderer/batch/output_template.h"

#include <gtest/gtest.h>

#include "renderer/base/errors.h"

namespace glint {
namespace {

TemplateValues values() {
  TemplateValues v;
  v.index = 7;
  v.stem = "Duck";
  v.scene = "the scene";
  v.camera = "front";
  return v;
}

TEST(OutputTemplate, FieldsAreReplaced) {
  EXPECT_EQ(expand_output_template("out/{stem}_{index}.png", values()), "out/Duck_7.png");
  EXPECT_EQ(expand_output_template("{index:04}-{camera}-{scene}.exr", values()), "0007-front-the scene.exr");
  EXPECT_EQ(expand_output_template("{index:01}", values()), "7");
  EXPECT_EQ(expand_output_template("plain.png", values()), "plain.png");
  EXPECT_EQ(expand_output_template("{{literal}}_{index}.png", values()), "{literal}_7.png");
}

TEST(OutputTemplate, NamesCannotLeaveTheFolder) {
  TemplateValues v = values();
  v.scene = "../../etc/x";
  v.camera = "";
  EXPECT_EQ(expand_output_template("out/{scene}.png", v), "out/_._.._etc_x.png");
  EXPECT_EQ(expand_output_template("out/{camera}.png", v), "out/_.png");
}

TEST(OutputTemplate, FieldsAreReported) {
  const TemplateFields none = template_fields("a.png");
  EXPECT_FALSE(none.any());
  const TemplateFields some = template_fields("{index:03}/{camera}.png");
  EXPECT_TRUE(some.index);
  EXPECT_TRUE(some.camera);
  EXPECT_FALSE(some.stem);
  EXPECT_FALSE(some.scene);
}

TEST(OutputTemplate, PassNamesAFilePerPass) {
  TemplateValues v = values();
  v.pass = "depth";
  EXPECT_EQ(expand_output_template("out/{stem}.{pass}.exr", v), "out/Duck.depth.exr");
  EXPECT_TRUE(template_fields("{pass}.exr").pass);
  EXPECT_TRUE(template_fields("{pass}.exr").any());
  EXPECT_FALSE(template_fields("{camera}.exr").pass);
}

TEST(OutputTemplate, FrameNumbersASequence) {
  TemplateValues v = values();
  v.frame = 12;
  EXPECT_EQ(expand_output_template("seq/{frame:04}.png", v), "seq/0012.png");
  EXPECT_EQ(expand_output_template("{stem}_{frame}.exr", v), "Duck_12.exr");
  EXPECT_TRUE(template_fields("{frame:03}.png").frame);
  EXPECT_THROW(template_fields("{camera:03}.png"), UsageError);
}

TEST(OutputTemplate, MistakesAreUsageErrors) {
  for (const char* bad : {"{nme}.png", "{index.png", "a}.png", "{index:4}.png", "{stem:04}.png", "{index:0x}.png",
                          "{index:00}.png", "{}.png"}) {
    EXPECT_THROW(template_fields(bad), UsageError) << bad;
  }
  try {
    template_fields("{nme}.png");
  } catch (const UsageError& error) {
    EXPECT_STREQ(error.what(), "output template '{nme}.png': unknown field {nme}");
  }
}

}  // namespace
}  // namespace glint
