// flapbody generate MORPHOLOGY.json -o MODEL.urdf: morphological parameters (docs/theory/MODEL.md
// §4, docs/MORPHOLOGY.md) to a URDF with exact thin-plate wing inertials and the extension.
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/app_common.h"
#include "plugin/model_description.h"
#include "plugin/morphology.h"
#include "plugin/urdf_writer.h"

namespace flapbody::app {

namespace {

struct GenerateOptions {
  std::string morphology, out;
  bool json = false;
};

void run(const GenerateOptions& o) {
  checkOutputPath("-o", o.out);
  const Morphology m = readMorphologyJson(o.morphology);
  const std::string urdf = writeUrdf(m);
  // The generated file must load: check before it replaces anything.
  const ModelDescription d = parseModelString(urdf, o.out);
  FlapModel::build(d);
  writeOutputFile(o.out, [&](std::ostream& out) { out << urdf; });
  if (o.json) {
    printJson({{"morphology", o.morphology},
               {"out", o.out},
               {"name", d.name},
               {"links", d.links.size()},
               {"joints", d.joints.size()},
               {"wings", d.wings.size()}});
  } else {
    std::cout << "wrote " << o.out << " (" << d.name << ": " << d.links.size() << " links, "
              << d.joints.size() << " joints, " << d.wings.size() << " wings)\n";
  }
}

}  // namespace

void registerGenerate(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* sub =
      app.add_subcommand("generate", "Generate a URDF model from a morphology JSON file");
  sub->add_option("MORPHOLOGY", o->morphology, "morphology JSON (see docs/MORPHOLOGY.md)")
      ->required();
  sub->add_option("-o,--out", o->out, "URDF file to write")->required();
  sub->add_flag("--json", o->json, "print JSON");
  sub->callback([o] { run(*o); });
}

}  // namespace flapbody::app
