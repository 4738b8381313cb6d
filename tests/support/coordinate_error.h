#pragma once
// The shape of a test that expects a library call to refuse a coordinate: run the call, expect a
// CoordinateError of the given kind naming the given coordinate, and hand back its message for
// checks of the wording:
//
//   const std::string what = expectCoordinateError([&] { solveHoverOrbit(map, o); },
//                                                  CoordinateError::Kind::Unknown, "swng");
//   EXPECT_NE(what.find("initial guess coordinate 'swng'"), std::string::npos) << what;
#include <gtest/gtest.h>

#include <string>

#include "plugin/coordinate_values.h"

namespace flapbody::test {

/// The message of the CoordinateError that `call` throws; a test failure (and "") when it
/// throws none, and failures when its kind or coordinate differ.
template <class Call>
std::string expectCoordinateError(Call&& call, CoordinateError::Kind kind,
                                  const std::string& coordinate) {
  try {
    call();
    ADD_FAILURE() << "the coordinate '" << coordinate << "' was accepted";
  } catch (const CoordinateError& e) {
    EXPECT_EQ(e.getKind(), kind);
    EXPECT_EQ(e.getCoordinate(), coordinate);
    return e.what();
  }
  return {};
}

}  // namespace flapbody::test
