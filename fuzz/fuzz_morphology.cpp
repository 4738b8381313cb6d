// libFuzzer target: arbitrary bytes as a morphology JSON through the `flapbody generate` path
// (parse and validate the morphology, write the URDF) and on through the model loader (parse
// the generated URDF, build the Simbody system). Every morphology the validation accepts must
// give a URDF the loader accepts or refuses with an exception; a crash, a sanitizer report, a
// leak or a hang is a finding.
#include <Simbody.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "plugin/flap_model.h"
#include "plugin/model_description.h"
#include "plugin/model_error.h"
#include "plugin/morphology.h"
#include "plugin/urdf_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const flapbody::Morphology morphology = flapbody::parseMorphologyJson(text, "fuzz.json");
    const std::string urdf = flapbody::writeUrdf(morphology);
    const flapbody::FlapModel model =
        flapbody::FlapModel::build(flapbody::parseModelString(urdf, "generated.urdf"));
  } catch (const flapbody::ModelError&) {
  } catch (const SimTK::Exception::Base&) {
  } catch (const std::exception&) {
  }
  return 0;
}
