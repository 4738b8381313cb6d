#pragma once
// The one number formatter of the commands' text (messages, summaries, report tables), with the
// precision chosen by what the number is for:
//
//   formatNumber(30.25, NumberUse::Value)    "30.25"  a value as given: the shortest text that
//   formatNumber(90.0, NumberUse::Value)     "90"     reads back as the same double, whole
//                                                     numbers without exponent (what a user
//                                                     types back: --from, a swept value)
//   formatNumber(1e12, NumberUse::Message)   "1e+12"  a derived quantity in a message: six
//   formatNumber(2.0e7 / 3, NumberUse::Message) "6.66667e+06"  significant digits
//   formatNumber(2.0956e-3, 3)               "0.0021" a table cell: the digits its column needs
//   formatNumber(0.1, 0)                     "0.1"    0 digits: the shortest round trip
//   formatComplex(-1.5, -2, 4)               "-1.5 - 2i"
//   formatSeconds(12.345)                    "12.3"   seconds in a progress line
//
// Text streams that print many numbers set their precision once, by purpose: kSummaryDigits,
// kTableDigits, kStudyDigits, kDifferenceDigits, kRoundTripDigits (never a bare number).
//
// NaN and infinities are spelled "nan", "inf", "-inf". JSON output never goes through here:
// nlohmann-json writes every double so that it reads back exactly.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "plugin/model_error.h"

namespace flapbody::app {

enum class NumberUse {
  Value,    ///< the shortest round trip, whole numbers plain (plugin/model_error.h's rule)
  Message,  ///< six significant digits, as printf's %g
};

/// x with `significant_digits` significant digits (%.*g); 0: the shortest text that reads back
/// as the same double.
inline std::string formatNumber(double x, int significant_digits) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  if (significant_digits > 0) {
    std::snprintf(buf, sizeof buf, "%.*g", significant_digits, x);
    return buf;
  }
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

/// Digits of a message's derived quantity: enough to tell two values apart by eye, few enough
/// to read ("1e+12", "0.00201").
constexpr int kMessageDigits = 6;

/// Significant digits of a command's text summary (info, trim, orbit, a sweep's rows): those of
/// a message's derived quantity.
constexpr int kSummaryDigits = kMessageDigits;
/// Significant digits of a command's text tables (matrices, eigenvalues, derivatives, sampled
/// states): five tell modes apart and keep an 8 x 8 matrix within a terminal's width.
constexpr int kTableDigits = 5;
/// Significant digits of the frequency study's wide table (one row per factor, many columns).
constexpr int kStudyDigits = 4;
/// Significant digits of differences, observed orders and their spreads: how big, not what.
constexpr int kDifferenceDigits = 3;
/// Digits of numbers written as text for a program to read back (CSV time series): every double
/// round-trips with 17.
constexpr int kRoundTripDigits = 17;

/// Seconds as progress and summary lines show them: fixed-point with `decimals` decimals
/// ("12.3").
inline std::string formatSeconds(double seconds, int decimals = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, seconds);
  return buf;
}

inline std::string formatNumber(double x, NumberUse use = NumberUse::Value) {
  switch (use) {
    case NumberUse::Message:
      return formatNumber(x, kMessageDigits);
    case NumberUse::Value:
      break;
  }
  return flapbody::formatNumber(x);
}

/// re +- im i, both parts with `significant_digits` significant digits; a real number alone.
inline std::string formatComplex(double re, double im, int significant_digits) {
  if (im == 0) return formatNumber(re, significant_digits);
  return formatNumber(re, significant_digits) + (im < 0 ? " - " : " + ") +
         formatNumber(std::abs(im), significant_digits) + "i";
}

}  // namespace flapbody::app
