// formatNumber and formatComplex (apps/number_format.h), the commands' one number formatter,
// against independent renderings: the C++ stream (whose default is what messages showed before
// the formatter was shared), strtod for the round trip, and the digit count the precision
// names.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>

#include "apps/number_format.h"

namespace {

using flapbody::app::formatComplex;
using flapbody::app::formatNumber;
using flapbody::app::formatSeconds;
using flapbody::app::kDifferenceDigits;
using flapbody::app::kRoundTripDigits;
using flapbody::app::kStudyDigits;
using flapbody::app::kSummaryDigits;
using flapbody::app::kTableDigits;
using flapbody::app::NumberUse;

std::string streamed(double v, int digits) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

// Values from 1e-12 to 1e12 of both signs, with every mantissa bit in use.
std::vector<double> sampleValues() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-12, 12), sign(-1, 1);
  std::vector<double> v = {0.1, 1.648e-3, 2.0800000000000001e-07, 26.3, 1e12, 2e7 / 3};
  for (int i = 0; i < 200; ++i)
    v.push_back(std::copysign(std::pow(10.0, exponent(rng)), sign(rng)));
  return v;
}

TEST(NumberFormat, MessageIsTheStreamsDefault) {
  for (double v : sampleValues()) EXPECT_EQ(formatNumber(v, NumberUse::Message), streamed(v, 6));
  EXPECT_EQ(formatNumber(1e12, NumberUse::Message), "1e+12");  // the bad-input catalogue's C05
}

TEST(NumberFormat, SignificantDigitsAreThoseOfTheStream) {
  for (int digits : {1, 2, 3, 5, 6, 10, 17})
    for (double v : sampleValues()) EXPECT_EQ(formatNumber(v, digits), streamed(v, digits));
}

TEST(NumberFormat, ValueIsTheShortestRoundTrip) {
  for (double v : sampleValues()) {
    const std::string text = formatNumber(v, NumberUse::Value);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
    // One significant digit fewer no longer reads back (unless the value is whole, which is
    // written out in full).
    const std::string zero_digits = formatNumber(v, 0);
    EXPECT_EQ(std::strtod(zero_digits.c_str(), nullptr), v) << zero_digits;
    if (v != std::trunc(v)) {
      EXPECT_EQ(text, zero_digits);
      int digits = 1;
      while (std::strtod(streamed(v, digits).c_str(), nullptr) != v) ++digits;
      EXPECT_EQ(text, streamed(v, digits));
    }
  }
}

TEST(NumberFormat, WholeValuesHaveNoExponent) {
  EXPECT_EQ(formatNumber(90.0, NumberUse::Value), "90");
  EXPECT_EQ(formatNumber(-200.0), "-200");
  EXPECT_EQ(formatNumber(1e12, NumberUse::Value), "1000000000000");
}

TEST(NumberFormat, NonFiniteValuesAreNamed) {
  const double inf = std::numeric_limits<double>::infinity();
  for (int digits : {0, 3, 6}) {
    EXPECT_EQ(formatNumber(inf, digits), "inf");
    EXPECT_EQ(formatNumber(-inf, digits), "-inf");
    EXPECT_EQ(formatNumber(std::nan(""), digits), "nan");
  }
  EXPECT_EQ(formatNumber(inf, NumberUse::Message), "inf");
}

TEST(NumberFormat, SecondsAreFixedPoint) {
  EXPECT_EQ(formatSeconds(12.345), "12.3");
  EXPECT_EQ(formatSeconds(0.04), "0.0");
  EXPECT_EQ(formatSeconds(1234.5, 0), "1234") << "round half to even, as printf";
  EXPECT_EQ(formatSeconds(59.6, 0), "60");
}

// A stream set to one of the precision constants prints what formatNumber prints with it: the
// tables' constants and the formatter agree.
TEST(NumberFormat, StreamPrecisionConstantsMatchTheFormatter) {
  for (const int digits :
       {kSummaryDigits, kTableDigits, kStudyDigits, kDifferenceDigits, kRoundTripDigits})
    for (const double v : sampleValues())
      EXPECT_EQ(streamed(v, digits), formatNumber(v, digits)) << v << " at " << digits;
}

TEST(NumberFormat, ComplexJoinsTheParts) {
  EXPECT_EQ(formatComplex(-1.5, -2, 4), "-1.5 - 2i");
  EXPECT_EQ(formatComplex(0.25, 1.0 / 3, 3), "0.25 + 0.333i");
  EXPECT_EQ(formatComplex(2, 0, 6), "2");
}

}  // namespace
