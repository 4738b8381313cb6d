#pragma once
// Entries of a symmetric block in a command's JSON, found by the coordinate names the JSON
// carries beside it ("symmetric_names"), never by position: the paper's A_63 is
// d(theta-ddot)/d(theta) wherever a surge or another coordinate shifts the block's order.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace flapbody::test {

/// j[matrix_key][row][column], row and column by name in j["symmetric_names"]; throws
/// std::out_of_range naming the coordinate when it is not there.
inline nlohmann::json symmetricEntry(const nlohmann::json& j, const std::string& matrix_key,
                                     const std::string& row, const std::string& column) {
  const auto names = j.at("symmetric_names").get<std::vector<std::string>>();
  const auto index = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::out_of_range("no symmetric coordinate " + name);
    return static_cast<size_t>(it - names.begin());
  };
  return j.at(matrix_key).at(index(row)).at(index(column));
}

}  // namespace flapbody::test
