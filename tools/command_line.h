// Command-line parsing shared by the tools: --help and --version exit 0; a usage error is one line on stderr.
#pragma once

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <vector>

namespace oic {

// Every usage error reads like the tools' other errors (README, "Errors"): the option, the value as given,
// and what was expected: "oicenc: error: invalid argument: --resolution 'abc': expected an integer from 1 to
// 65536". The validators below say "'VALUE': expected ..."; CLI11 puts the option's name and ": " in front.

// An integer in [lo, hi].
inline CLI::Validator IntegerIn(long long lo, long long hi) {
  const std::string expected = "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, expected](std::string& text) -> std::string {
        long long value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data() + (!text.empty() && text[0] == '+'), end, value);
        if (text.empty() || ec != std::errc() || ptr != end || value < lo || value > hi) {
          return "'" + text + "': " + expected;
        }
        return {};
      },
      "INT in " + std::to_string(lo) + ".." + std::to_string(hi), "IntegerIn");
}

// A finite number with lo < x < hi (open ends) or lo <= x <= hi, as `interval` names it: "(0, 1]", "(0,
// 180)".
inline CLI::Validator NumberIn(double lo, double hi, bool lo_open, bool hi_open) {
  char interval[96];
  std::snprintf(interval, sizeof interval, "%c%g, %g%c", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
  const std::string expected = std::string("expected a number in ") + interval;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = text.empty() ? 0 : std::strtod(text.c_str(), &end);
        const bool above = lo_open ? value > lo : value >= lo;
        const bool below = hi_open ? value < hi : value <= hi;
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) || !above || !below) {
          return "'" + text + "': " + expected;
        }
        return {};
      },
      std::string("NUMBER in ") + interval, "NumberIn");
}

// One of `names`, spelt exactly.
inline CLI::Validator OneOf(std::vector<std::string> names) {
  std::string list;
  for (size_t i = 0; i < names.size(); ++i)
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return CLI::Validator(
      [names, list](std::string& text) -> std::string {
        if (std::find(names.begin(), names.end(), text) != names.end()) return {};
        return "'" + text + "': expected " + list;
      },
      "{" + list + "}", "OneOf");
}

// A memory size: a number with an optional binary unit K, M, G or T (any case, with or without "iB" or "B"):
// "4G", "512MiB", "1.5g", "1000000". nullopt when it is not one, or is below 1 MiB or above 2^50 bytes.
inline std::optional<uint64_t> ParseMemorySize(const std::string& text) {
  char* end = nullptr;
  const double number = text.empty() ? -1 : std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(number) || number <= 0) return std::nullopt;
  std::string unit(end);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (unit.size() > 1 && unit.back() == 'B') unit.pop_back();
  if (unit.size() == 2 && unit.back() == 'I') unit.pop_back();
  const std::string units = "KMGT";
  double scale = 1;
  if (!unit.empty()) {
    const size_t k = units.find(unit[0]);
    if (unit.size() != 1 || k == std::string::npos) return std::nullopt;
    scale = static_cast<double>(uint64_t{1} << (10 * (k + 1)));
  }
  const double bytes = number * scale;
  if (bytes < static_cast<double>(uint64_t{1} << 20) || bytes > static_cast<double>(uint64_t{1} << 50))
    return std::nullopt;
  return static_cast<uint64_t>(bytes);
}

inline CLI::Validator MemorySize() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (ParseMemorySize(text)) return {};
        return "'" + text + "': expected a size such as 4G, 512M or 2.5GiB (1 MiB to 1 PiB)";
      },
      "", "MemorySize");
}

// The memory every run of a tool stays within unless told otherwise: well below a machine of today, well
// above what ordinary inputs need.
inline constexpr const char* kDefaultMemoryLimit = "4G";

// --memory-limit SIZE into *limit (default kDefaultMemoryLimit); `what` says what it bounds.
inline void AddMemoryLimitOption(CLI::App& app, std::string* limit, const std::string& what) {
  app.add_option(
         "--memory-limit", *limit,
         what +
             " (K, M, G, T units); work that would need more is refused before it starts, naming what "
             "it would need")
      ->check(MemorySize())
      ->type_name("SIZE")
      ->capture_default_str();
}

// CLI11's own messages in that form: "--resolution: 'abc': ..." loses its first colon, the rest are prefixed.
inline std::string UsageMessage(const CLI::ParseError& e) {
  std::string message = e.what();
  if (const size_t quote = message.find(": '"); quote != std::string::npos && message.rfind("--", 0) == 0) {
    message.erase(quote, 1);
  }
  if (const std::string extra = "The following argument was not expected: "; message.rfind(extra, 0) == 0) {
    message = "unexpected argument '" + message.substr(extra.size()) + "'";
  } else if (const std::string extras = "The following arguments were not expected: ";
             message.rfind(extras, 0) == 0) {
    message = "unexpected arguments: " + message.substr(extras.size());
  }
  return "invalid argument: " + message;
}

// nullopt when the tool should go on; otherwise the exit code to return.
inline std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv, const char* tool) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "%s: error: %s (see --help)\n", tool, UsageMessage(e).c_str());
    return 2;
  }
  return std::nullopt;
}

// The flags every tool has: -q and --version.
inline void AddCommonFlags(CLI::App& app, const char* tool, const char* version, bool* quiet) {
  app.add_flag("-q,--quiet", *quiet, "No summary line, no warnings and no progress bar (errors still print)");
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
