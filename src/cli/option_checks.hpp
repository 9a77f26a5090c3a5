// Command-line value checks that CLI11's own do not make: CLI::Range and CLI::PositiveNumber let
// NaN through (every comparison with it is false), and an unsigned option takes "-1" (wrapped to
// 2^64 - 1) or saturates 2^64 without a word.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

namespace rb5::cli {

/// A finite number in [lo, hi] (in (lo, hi] with `lo_open`).
inline CLI::Validator finite_in(double lo, double hi, bool lo_open = false) {
  std::ostringstream range;
  range << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
  const std::string text_range = range.str();
  return CLI::Validator(
      [lo, hi, lo_open, text_range](std::string& text) -> std::string {
        double v = 0.0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          return "'" + text + "' is not a number";
        }
        if (used != text.size()) return "'" + text + "' is not a number";
        if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
        if (v < lo || v > hi || (lo_open && v == lo)) {
          return "'" + text + "' is not in " + text_range;
        }
        return {};
      },
      "FINITE in " + text_range);
}

/// A finite number > 0 (up to `hi`).
inline CLI::Validator finite_positive(double hi = 1e12) {
  return finite_in(0.0, hi, true);
}

/// A whole number in [0, 2^64 - 1], decimal digits only.
inline CLI::Validator uint64_text() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [stop, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || text[0] == '-' || text[0] == '+' || ec == std::errc::invalid_argument ||
            stop != end) {
          return "'" + text + "' is not a whole number >= 0";
        }
        if (ec == std::errc::result_out_of_range) {
          return "'" + text + "' is larger than 2^64 - 1";
        }
        return {};
      },
      "UINT64");
}

}  // namespace rb5::cli
