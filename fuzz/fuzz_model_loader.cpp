// libFuzzer target: arbitrary bytes as a model file (URDF + flapbody extension) through the
// whole loading path: parse, validate, build the Simbody system, realize its default state to
// accelerations. A refusal is an exception (ModelError, std::exception, SimTK::Exception::Base)
// and counts as success; a crash, a sanitizer report, a leak or a hang is a finding.
#include <Simbody.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "plugin/flap_model.h"
#include "plugin/model_description.h"
#include "plugin/model_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const flapbody::ModelDescription description = flapbody::parseModelString(text, "fuzz.urdf");
    const flapbody::FlapModel model = flapbody::FlapModel::build(description);
    SimTK::State state = model.getDefaultState();
    model.getSystem().realize(state, SimTK::Stage::Acceleration);
  } catch (const flapbody::ModelError&) {
  } catch (const SimTK::Exception::Base&) {
  } catch (const std::exception&) {
  }
  return 0;
}
