// flapbody: flight dynamics of flapping wings (Hassan & Taha, Part II) on Simbody.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "apps/app_common.h"

int main(int argc, char** argv) {
  CLI::App app{"flapbody: flight dynamics of flapping wings on Simbody (trim, stability)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "flapbody 0.1.0");
  flapbody::app::registerGenerate(app);
  flapbody::app::registerInfo(app);
  flapbody::app::registerSimulate(app);
  flapbody::app::registerTrim(app);
  flapbody::app::registerStability(app);
  flapbody::app::registerOrbit(app);
  flapbody::app::registerFloquet(app);
  flapbody::app::registerConvergence(app);
  flapbody::app::registerReport(app);
  flapbody::app::registerSweep(app);
  flapbody::app::registerView(app);
  // CLI11 answers a misspelt command with "A subcommand is required": name it instead.
  if (argc > 1 && argv[1][0] != '-') {
    const CLI::App& registered = app;
    std::string known;
    bool found = false;
    for (const CLI::App* sub : registered.get_subcommands([](const CLI::App*) { return true; })) {
      known += (known.empty() ? "" : ", ") + sub->get_name();
      found = found || sub->get_name() == argv[1];
    }
    if (!found) {
      std::cerr << "flapbody: error: unknown command '" << argv[1] << "' (commands: " << known
                << ")\n";
      return 1;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "flapbody: error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
