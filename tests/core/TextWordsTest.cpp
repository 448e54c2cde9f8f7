#include "core/TextWords.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace volfocus {
namespace {

TEST(TextWordsTest, SplitsOnRunsOfSpacesAndTabsOnly) {
    struct Row {
        const char* what;
        std::string line;
        std::vector<std::string> words;
    };
    const std::vector<Row> rows = {
        {"empty", "", {}},
        {"blank", " \t  ", {}},
        {"one word", "lut", {"lut"}},
        {"leading and trailing", "  a b\t", {"a", "b"}},
        {"mixed runs", "0\t \t255  128", {"0", "255", "128"}},
        {"a carriage return is part of a word", "a b\r", {"a", "b\r"}},
        {"other punctuation stays", "=x,y;z", {"=x,y;z"}},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        std::vector<std::string> got;
        for (const auto w : splitWords(row.line)) got.emplace_back(w);
        EXPECT_EQ(got, row.words);
    }
}

TEST(TextWordsTest, TrimDropsSpacesTabsAndCarriageReturnsAtTheEnds) {
    struct Row {
        const char* what;
        std::string text, trimmed;
    };
    const std::vector<Row> rows = {
        {"nothing to drop", "a b", "a b"},
        {"both ends", " \ta b\t ", "a b"},
        {"a Windows line end", "value = 1\r", "value = 1"},
        {"blank", " \t\r ", ""},
        {"empty", "", ""},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        EXPECT_EQ(std::string(trim(row.text)), row.trimmed);
    }
}

}  // namespace
}  // namespace volfocus
