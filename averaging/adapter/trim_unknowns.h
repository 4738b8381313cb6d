#pragma once
// The trim's unknowns chosen by the caller (docs/theory/AVERAGING.md §7.5). By default the
// first-order trim solves for U and the mean velocities, and adds the bias tau_0 and the mean flap
// angles when a residual is left (docs/theory/AVERAGING.md §7.2). A caller who knows what balances
// their vehicle names the unknowns instead, and the trim solves exactly those, once:
//
//   TrimUnknowns u;
//   u.U = true;  u.bias = true;  u.positions = {"flap_R", "flap_L"};   // the moment balance
//   AveragingSettings s;  s.unknowns = u;
//   AveragedTrim t = calcAveragedTrim(model, s);   // t.unknowns: "mean velocities", "U", ...
//
// The mean velocities are always unknowns (Lambda_1's position rows are not q-dot = u where b
// switches with the wing pitch, docs/theory/AVERAGING.md §7.1). A parameter that is not an unknown
// keeps its value: U the settings' U, else the model's amplitude, else the eq.-19 value; tau_0 the
// model's bias. The positions that are not unknowns keep the operating point's values
// (settings.at), and a position that is an unknown starts from its value there. The problem may be
// over- or under-determined: the trim is solved in the least-squares, least-norm sense (trim.h),
// and a residual left over is a TrimError that names the unknowns.
#include <string>
#include <vector>

namespace flapbody::averaging {

struct TrimUnknowns {
  bool U = false;                      ///< the amplitude per actuated joint
  bool bias = false;                   ///< the bias tau_0 per actuated joint
  std::vector<std::string> positions;  ///< position coordinates freed from the operating point
};

/// The state index of each of u.positions among names (the state x = [q; u], positions first,
/// nq of them). Throws CoordinateError (plugin/coordinate_values.h) for a name the state does
/// not have or one given twice, std::invalid_argument for a velocity.
std::vector<int> findPositionUnknowns(const TrimUnknowns& u, const std::vector<std::string>& names,
                                      int nq);

/// The unknowns as results list them: "mean velocities" first, then "U", "tau_0" and the
/// position names in the order given.
std::vector<std::string> listTrimUnknowns(const TrimUnknowns& u);

}  // namespace flapbody::averaging
