#pragma once
// Values of state coordinates given by name: an operating point of the averaging, a guess of
// the orbit's state at t = 0. The user's order is kept (the first of two entries that clash is
// the one a message names), and numbers stay numbers (no text between the caller and the
// state):
//
//   CoordinateValues at = {{"flap_left", -0.5}, {"heave_dot", 2e-3}};   // SI: rad, m, rad/s, m/s
//   std::vector<int> i = resolveCoordinates(at, model.getStateNames(), "operating point");
//     // i[k]: the index of at[k] in the state, or CoordinateError naming the coordinate
//
// CoordinateError says which rule an entry broke (a name the state does not have, a name given
// twice, a value that is not finite, a coordinate that another setting fixes) and keeps the
// name, so that a front end can put the error in its own words (its flag, its syntax).
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace flapbody {

using CoordinateValues = std::vector<std::pair<std::string, double>>;

class CoordinateError : public std::invalid_argument {
 public:
  enum class Kind {
    Unknown,     ///< the state has no coordinate of that name
    GivenTwice,  ///< the name appears twice
    NotFinite,   ///< the value is NaN or infinite
    Fixed,       ///< another setting sets this coordinate (the message says which)
  };
  /// what: the whole message; names: the state's coordinate names (for Unknown).
  CoordinateError(Kind kind, std::string coordinate, std::vector<std::string> names,
                  const std::string& what)
      : std::invalid_argument(what),
        kind_(kind),
        coordinate_(std::move(coordinate)),
        names_(std::move(names)) {}
  Kind getKind() const { return kind_; }
  const std::string& getCoordinate() const { return coordinate_; }
  const std::vector<std::string>& getStateNames() const { return names_; }

 private:
  Kind kind_;
  std::string coordinate_;
  std::vector<std::string> names_;
};

/// "a, b, c": the names as a message lists them.
std::string joinNames(const std::vector<std::string>& names);

/// The index in `names` of every entry of `values`, in order. `role` names what the values are
/// in messages ("operating point" gives "operating point coordinate 'x' is not in the model (the
/// state is: ...)"). Throws CoordinateError for an unknown name, a name given twice or a value
/// that is not finite, at the first entry that breaks a rule.
std::vector<int> resolveCoordinates(const CoordinateValues& values,
                                    const std::vector<std::string>& names, const std::string& role);

}  // namespace flapbody
