// Command-line parsing shared by the tools: --help and --version exit 0; a usage error is one line on stderr.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>

namespace oic {

// nullopt when the tool should go on; otherwise the exit code to return.
inline std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv, const char* tool) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "%s: error: %s (see --help)\n", tool, e.what());
    return 2;
  }
  return std::nullopt;
}

}  // namespace oic
