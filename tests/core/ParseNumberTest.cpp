#include "core/ParseNumber.h"

#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace volfocus {
namespace {

TEST(ParseNumberTest, ReadsTheWholeTextAsAFiniteNumber) {
    struct Row {
        const char* what;
        std::string text;
        std::optional<double> number;  // nothing: refused
    };
    const std::vector<Row> rows = {
        {"a whole number", "12", 12.0},
        {"a fraction", "-0.25", -0.25},
        {"an exponent", "1e3", 1000.0},
        {"no digit before the point", ".5", 0.5},
        // The callers split words or trim first; a space inside a value is
        // a mistake to report, not to read past.
        {"spaces around", " 12 ", std::nullopt},
        {"a suffix", "1.5x", std::nullopt},
        {"a decimal comma (de_DE)", "1,5", std::nullopt},
        {"empty", "", std::nullopt},
        {"a plus sign", "+1", std::nullopt},
        {"hexadecimal", "0x10", std::nullopt},
        // No value VolFocus reads is infinite, and a NaN passes every range check.
        {"nan", "nan", std::nullopt},
        {"inf", "inf", std::nullopt},
        {"-infinity", "-infinity", std::nullopt},
        {"beyond double", "1e400", std::nullopt},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        const Result<double> got = parseNumber(row.text);
        ASSERT_EQ(got.ok(), row.number.has_value()) << (got.ok() ? "" : got.error().message);
        if (got.ok()) {
            EXPECT_EQ(*got, *row.number);
        }
    }
}

TEST(ParseNumberTest, NegativeZeroKeepsItsSign) {
    const Result<double> zero = parseNumber("-0");
    ASSERT_TRUE(zero.ok());
    EXPECT_EQ(*zero, 0.0);
    EXPECT_TRUE(std::signbit(*zero));
    const Result<int> whole = parseWholeNumber<int>("-0");
    ASSERT_TRUE(whole.ok());
    EXPECT_EQ(*whole, 0);
}

constexpr long long kMin = std::numeric_limits<long long>::min();
constexpr long long kMax = std::numeric_limits<long long>::max();

TEST(ParseNumberTest, ReadsWholeNumbersInTheirRange) {
    struct Row {
        const char* what;
        std::string text;
        long long min, max;
        std::optional<long long> number;  // nothing: refused
    };
    const std::vector<Row> rows = {
        {"in range", "255", 0, 255, 255},
        {"the lower end", "-3", -3, 3, -3},
        {"above the range", "256", 0, 255, std::nullopt},
        {"below the range", "-1", 0, 255, std::nullopt},
        {"beyond long long", "99999999999999999999", kMin, kMax, std::nullopt},
        {"a fraction", "1.5", kMin, kMax, std::nullopt},
        {"an exponent", "1e3", kMin, kMax, std::nullopt},
        {"spaces around", " 12 ", kMin, kMax, std::nullopt},
        {"a plus sign", "+1", kMin, kMax, std::nullopt},
        {"empty", "", kMin, kMax, std::nullopt},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        const Result<long long> got = parseWholeNumber<long long>(row.text, row.min, row.max);
        ASSERT_EQ(got.ok(), row.number.has_value()) << (got.ok() ? "" : got.error().message);
        if (got.ok()) {
            EXPECT_EQ(*got, *row.number);
        }
    }
}

TEST(ParseNumberTest, TheTypeIsARangeToo) {
    EXPECT_EQ(parseWholeNumber<std::int16_t>("32767").value(), 32767);
    EXPECT_FALSE(parseWholeNumber<std::int16_t>("32768").ok());
    EXPECT_FALSE(parseWholeNumber<std::uint16_t>("-1").ok());
    EXPECT_EQ(parseWholeNumber<std::uint16_t>("ff", 0, 0xffff, 16).value(), 0xff);
}

TEST(ParseNumberTest, MessagesQuoteTheText) {
    EXPECT_EQ(parseNumber("1.5x").error().message, "\"1.5x\" is not a finite number.");
    EXPECT_EQ(parseWholeNumber<int>("x1").error().message, "\"x1\" is not a whole number.");
    EXPECT_EQ(parseWholeNumber<int>("300", 0, 255).error().message, "\"300\" is outside 0 to 255.");
    EXPECT_EQ(parseWholeNumber<int>("g", 0, 255, 16).error().message, "\"g\" is not a whole number in base 16.");
}

// A kiosk configured for Germany: strtod would read "1,5" and stop at "1.5".
TEST(ParseNumberTest, DoesNotFollowTheLocale) {
    const std::string before = std::setlocale(LC_NUMERIC, nullptr);
    const char* german = nullptr;
    for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "de_DE"}) {
        if ((german = std::setlocale(LC_NUMERIC, name)) != nullptr) break;
    }
    if (german == nullptr) GTEST_SKIP() << "no de_DE locale is installed (locale -a), so none can be set";
    const Result<double> point = parseNumber("1.5");
    const Result<double> comma = parseNumber("1,5");
    std::setlocale(LC_NUMERIC, before.c_str());
    ASSERT_TRUE(point.ok());
    EXPECT_EQ(*point, 1.5);
    EXPECT_FALSE(comma.ok());
}

}  // namespace
}  // namespace volfocus
