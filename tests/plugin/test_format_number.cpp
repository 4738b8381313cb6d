// formatNumber (plugin/model_error.h): what every message shows of a value. Whole numbers read as
// themselves, everything else as the shortest text that reads back as the same double, and
// non-finite or huge values (a fuzzer found 1e308 reaching it) without undefined behaviour.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "plugin/model_error.h"

namespace {

using flapbody::formatNumber;

TEST(FormatNumber, WholeNumbersReadAsThemselves) {
  EXPECT_EQ(formatNumber(200), "200");
  EXPECT_EQ(formatNumber(-5), "-5");
  EXPECT_EQ(formatNumber(0), "0");
}

TEST(FormatNumber, OthersAreTheShortestRoundTrip) {
  for (double v : {0.1, 1.648e-3, 2.0800000000000001e-07, 1e15, 1e300, -1e-300, 26.3})
    EXPECT_EQ(std::strtod(formatNumber(v).c_str(), nullptr), v) << formatNumber(v);
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(1e15), "1e+15");
}

TEST(FormatNumber, NonFiniteValuesAreNamed) {
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(formatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(formatNumber(std::nan("")), "nan");
}

}  // namespace
