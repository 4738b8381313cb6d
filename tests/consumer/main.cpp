// Loads a model through the installed flapbody package and prints a few figures.
#include <cstdio>

#include "plugin/flap_model.h"
#include "plugin/hover_figures.h"
#include "plugin/model_description.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
#ifdef NDEBUG
  std::puts("NDEBUG is defined: the -UNDEBUG interface option did not reach this target");
  return 3;
#endif
  const flapbody::FlapModel m = flapbody::FlapModel::build(flapbody::readModelFile(argv[1]));
  SimTK::State s = m.getDefaultState();
  m.getSystem().realize(s, SimTK::Stage::Acceleration);
  const flapbody::HoverFigures h = flapbody::calcHoverFigures(m);
  std::printf("states %zu U_trim_eq19 %.6g\n", m.getStateNames().size(), h.U_trim_eq19);
  return h.U_trim_eq19 > 0 ? 0 : 1;
}
