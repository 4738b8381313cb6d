#pragma once
// CLI11's App by name only. The headers that register a command's options take a CLI::App and
// never need its definition; CLI11 2.1 is header-only and defines global validator objects, so
// every translation unit that includes <CLI/CLI.hpp> compiles much of it again (4.5 s of CPU
// for the header alone, measured at load 11). Only the files that add options include it.
namespace CLI {
class App;
}  // namespace CLI
