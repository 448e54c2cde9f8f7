#include "io/Json.h"

#include <gtest/gtest.h>

namespace volfocus::io {
namespace {

TEST(JsonTest, WritesSortedIndentedAndReadsBack) {
    Json doc;
    doc["name"] = "Doe^John \"JD\"";
    doc["dimensions"] = Json::numbers({512, 512, 183});
    doc["spacing_mm"] = Json::numbers({0.48242, 0.48242, 2.5});
    doc["resampled"] = true;
    doc["warnings"] = Json::Array{};
    doc["nested"]["x"] = -1.5e-7;
    const std::string text = doc.dump();
    EXPECT_EQ(text.find("\"dimensions\""), 4u);  // sorted: dimensions first
    EXPECT_NE(text.find("[512, 512, 183]"), std::string::npos);
    auto back = parseJson(text, "doc");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->find("name")->asString(), "Doe^John \"JD\"");
    EXPECT_EQ(back->find("spacing_mm")->asArray()[0].asNumber(), 0.48242);
    EXPECT_EQ(back->find("nested")->find("x")->asNumber(), -1.5e-7);
    EXPECT_TRUE(back->find("resampled")->asBool());
    EXPECT_EQ(back->dump(), text);
}

TEST(JsonTest, DecodesEscapesAndUnicode) {
    auto v = parseJson(R"(["a\nb", "\u00e9\ud83d\ude00", "tab\t"])", "s");
    ASSERT_TRUE(v.ok()) << v.error().message;
    EXPECT_EQ(v->asArray()[0].asString(), "a\nb");
    EXPECT_EQ(v->asArray()[1].asString(), "\xc3\xa9\xf0\x9f\x98\x80");
}

TEST(JsonTest, RejectsBrokenTextWithLineAndColumn) {
    struct Row {
        const char* text;
        const char* mentions;
    };
    const Row rows[] = {
        {"", "ends where a value should be"},
        {"{\"a\": 1,}", "expected a quoted key"},
        {"{\"a\": 1}\n x", "line 2, column 2"},
        {"[1, 2", "expected ',' or ']'"},
        {"{\"a\": 1, \"a\": 2}", "appears twice"},
        {"01", "unexpected text"},
        {"1e999", "out of range"},
        {"\"abc", "closing quote"},
        {"[\"\\ud800\"]", "surrogate"},
        {"nul", "unexpected character"},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.text);
        auto v = parseJson(row.text, "case.json");
        ASSERT_FALSE(v.ok());
        EXPECT_NE(v.error().message.find("case.json is not valid JSON"), std::string::npos);
        EXPECT_NE(v.error().message.find(row.mentions), std::string::npos) << v.error().message;
    }
    std::string deep(100, '[');
    EXPECT_FALSE(parseJson(deep, "deep").ok());
}

}  // namespace
}  // namespace volfocus::io
