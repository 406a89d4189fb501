#pragma once
// Command lines the same way in every executable: bad usage (an unknown option, a value of the wrong
// type, a value outside its range, NaN or infinity) is exit 2 with CLI11's message naming the option,
// `--help` is exit 0; and a validator for numeric options that, unlike CLI::Range, refuses NaN.
// Header-only (target ffi::cli).

#include <CLI/CLI.hpp>

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

namespace ffi::cli {

inline constexpr int kExitUsage = 2;  // docs/cli.md: 2 is bad usage or bad input, in every command

// Parses argv into `app`. Returns the exit code when the program should stop now (help printed: 0; bad
// usage: 2, after the message), nothing when it should go on.
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;
  }
  return std::nullopt;
}

// A finite number within [lo, hi] ("nan", "inf" and "1e400" are refused, naming the option).
inline CLI::Validator finiteIn(double lo, double hi) {
  const auto text = [](double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  };
  const std::string range = "[" + text(lo) + ", " + text(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& value) -> std::string {
        double v = 0.0;
        std::size_t used = 0;
        try {
          v = std::stod(value, &used);
        } catch (const std::exception&) {
          return "'" + value + "' is not a number";
        }
        if (used != value.size()) return "'" + value + "' is not a number";
        if (!std::isfinite(v) || v < lo || v > hi) return value + " is outside " + range;
        return "";
      },
      "FINITE in " + range);
}

}  // namespace ffi::cli
