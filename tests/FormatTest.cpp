/// @file tests/FormatTest.cpp
/// @brief Numbers as text (src/Format.cpp): printf's forms, and the shortest text that reads
/// back as the same double.
#include <vdbpack/Format.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

using namespace vdbpack;

TEST(Format, FormatNumberIsPrintfsG)
{
    EXPECT_EQ(formatNumber(0.38), "0.38");
    EXPECT_EQ(formatNumber(103), "103");
    EXPECT_EQ(formatNumber(1e-6), "1e-06");
    EXPECT_EQ(formatNumber(12345678, 4), "1.235e+07");
    EXPECT_EQ(formatNumber(2.0 / 3.0), "0.666667");
    // 17 significant digits read back as the same double.
    for (double v : {1.0 / 3.0, 0.1 + 0.2, 6.868285455319992, -1e-300})
        EXPECT_EQ(std::stod(formatNumber(v, 17)), v) << formatNumber(v, 17);
}

TEST(Format, FormatFixedKeepsItsDecimalsAndNeverTruncates)
{
    EXPECT_EQ(formatFixed(3.14159, 2), "3.14");
    EXPECT_EQ(formatFixed(0.5, 3), "0.500");
    EXPECT_EQ(formatFixed(12.0, 0), "12");
    EXPECT_EQ(formatFixed(1e300, 2).size(), 301u + 3u); // 1 and 300 zeros, the point, 2 decimals
}

TEST(Format, TomlNumberIsTheShortestRoundTripWithAPoint)
{
    EXPECT_EQ(tomlNumber(103), "103.0");
    EXPECT_EQ(tomlNumber(0.2), "0.2");
    EXPECT_EQ(tomlNumber(-2.5), "-2.5");
    EXPECT_EQ(tomlNumber(0.1 + 0.2), "0.30000000000000004");
    EXPECT_EQ(tomlNumber(1e22), "1e+22");
    EXPECT_EQ(tomlNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
    EXPECT_EQ(tomlNumber(std::numeric_limits<double>::infinity()), "inf");
    EXPECT_EQ(tomlNumber(-std::numeric_limits<double>::infinity()), "-inf");
    // strtod, not stod: stod refuses the subnormal 5e-324 as out of range.
    for (double v : {1.0 / 3.0, 6.868285455319992, 5e-324, 1.7976931348623157e308})
        EXPECT_EQ(std::strtod(tomlNumber(v).c_str(), nullptr), v) << tomlNumber(v);
}

TEST(Format, ShortNumberDropsOnlyATrailingPointZero)
{
    EXPECT_EQ(shortNumber(103.0), "103");
    EXPECT_EQ(shortNumber(-2), "-2");
    EXPECT_EQ(shortNumber(0.5), "0.5");
    EXPECT_EQ(shortNumber(10.25), "10.25");
    EXPECT_EQ(shortNumber(1e22), "1e+22");
}
