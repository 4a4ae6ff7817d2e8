#pragma once
/// @file optionChecks.h
/// CLI11 validators for rigbench-cli options that CLI11's own checks let through:
/// CLI::PositiveNumber and CLI::NonNegativeNumber accept "nan" (every comparison with NaN is
/// false), and an empty path is a path to nothing. A refused option exits with CLI11's
/// validation code (105) and the message "--option: <rule>".

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

namespace rigbench::cli {

/// Which numbers a numeric option accepts beyond being finite.
enum class NumberRule { Any, Positive, NonNegative };

/// A finite decimal number (not nan, inf or an overflow such as 1e999), positive or
/// non-negative as `rule` says.
inline CLI::Validator finiteNumber(NumberRule rule) {
  const char* description = rule == NumberRule::Positive      ? "FINITE > 0"
                            : rule == NumberRule::NonNegative ? "FINITE >= 0"
                                                              : "FINITE";
  return CLI::Validator(
      [rule](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double x = std::strtod(begin, &end);
        if (end == begin || *end != '\0') return "'" + text + "' is not a number";
        if (!std::isfinite(x) || errno == ERANGE) {
          return "'" + text + "' is not a finite number";
        }
        if (rule == NumberRule::Positive && !(x > 0.0)) return "'" + text + "' must be > 0";
        if (rule == NumberRule::NonNegative && !(x >= 0.0)) {
          return "'" + text + "' must be >= 0";
        }
        return std::string();
      },
      description);
}

/// A non-empty path (an empty --db would fall back to the default database unnoticed).
inline CLI::Validator nonEmptyPath() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "must not be empty (leave the option out for the default)"
                            : std::string();
      },
      "PATH");
}

}  // namespace rigbench::cli
