// Command-line parsing shared by the tools: --help and --version exit 0; a usage error is one line on stderr.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <new>
#include <optional>
#include <string>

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

// The flags every tool has: -q and --version.
inline void AddCommonFlags(CLI::App& app, const char* tool, const char* version, bool* quiet) {
  app.add_flag("-q,--quiet", *quiet, "No summary line and no progress bar");
  app.set_version_flag("--version", std::string(tool) + " " + version);
}

// Runs the tool's work; an exception that escapes it (out of memory, above all) still ends in one line on
// stderr and a non-zero exit, never an abort.
template <class Work>
int RunReportingExceptions(const char* tool, Work&& work) {
  try {
    return work();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: error: out of memory\n", tool);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
  }
  return 1;
}

}  // namespace oic
