#pragma once
// CLI11's parse errors in the one-line form of every other error of the tools,
// "tool: --option: why" (exit 1); --help and similar "errors" print as CLI11 does (exit 0).
// Header only: the library itself does not depend on CLI11, the tools include this.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <iostream>
#include <string>

#include "core/error.hpp"

namespace taifun {

namespace detail {

// Numbers of more than 15 digits (CLI11 prints the range of PositiveNumber as the 309-digit
// maximum of double) shortened to 6 significant digits.
inline std::string shorten_numbers(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) {
      out.push_back(s[i++]);
      continue;
    }
    std::size_t j = i;
    while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.')) ++j;
    const std::string number = s.substr(i, j - i);
    if (number.size() > 15) {
      try {
        out += fmt::format("{:.6g}", std::stod(number));
      } catch (const std::exception&) {
        out += number.substr(0, 15) + "...";
      }
    } else {
      out += number;
    }
    i = j;
  }
  return out;
}

inline bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace detail

// "--divergence-bound: Value inf not in range 0 to 1.79769e+308", "case: required", ...
inline std::string cli_message(const CLI::ParseError& e) {
  std::string m = e.what();
  for (char& c : m)
    if (c == '\n' || c == '\r') c = ' ';
  while (!m.empty() && m.back() == ' ') m.pop_back();
  const std::string allowed = "The value ", allowed_mid = " is not an allowed value for ";
  const std::string convert = "Could not convert: ";
  const std::string extra1 = "The following argument was not expected: ";
  const std::string extra2 = "The following arguments were not expected: ";
  if (detail::starts_with(m, allowed) && m.find(allowed_mid) != std::string::npos) {
    const std::size_t mid = m.find(allowed_mid);
    m = fmt::format("{}: not an allowed value (got '{}')", m.substr(mid + allowed_mid.size()),
                    m.substr(allowed.size(), mid - allowed.size()));
  } else if (detail::starts_with(m, convert) && m.find(" = ") != std::string::npos) {
    const std::size_t eq = m.find(" = ");
    m = fmt::format("{}: not a valid value (got '{}')",
                    m.substr(convert.size(), eq - convert.size()), m.substr(eq + 3));
  } else if (detail::starts_with(m, extra1)) {
    m = fmt::format("{}: unexpected argument (see --help)", m.substr(extra1.size()));
  } else if (detail::starts_with(m, extra2)) {
    m = fmt::format("{}: unexpected arguments (see --help)", m.substr(extra2.size()));
  } else if (m.size() > 12 && m.compare(m.size() - 12, 12, " is required") == 0) {
    m = m.substr(0, m.size() - 12) + ": required (see --help)";
  }
  // "--x: Value V not in range A to B" (CLI::Range, PositiveNumber, NonNegativeNumber).
  const std::size_t value = m.find(": Value "), range = m.find(" not in range ");
  const std::size_t to = range == std::string::npos ? range : m.find(" to ", range);
  if (value != std::string::npos && range != std::string::npos && to != std::string::npos &&
      value < range) {
    const auto number = [](const std::string& t) {
      try {
        return fmt::format("{:g}", std::stod(t));
      } catch (const std::exception&) {
        return t;
      }
    };
    const std::string got = m.substr(value + 8, range - value - 8);
    const std::string lo = number(m.substr(range + 14, to - range - 14));
    const std::string hi = number(m.substr(to + 4));
    // PositiveNumber's minimum is DBL_MIN, printed by CLI11 as 0.000000: "0" here.
    m = fmt::format("{}: not a number from {} to {} (got '{}')", m.substr(0, value), lo, hi, got);
  }
  m = detail::shorten_numbers(m);
  if (m.size() > 300) m = m.substr(0, 300) + "...";
  return m;
}

// In a tool's main: catch (const CLI::ParseError& e) { return cli_exit(app, e, "taifun-run"); }
inline int cli_exit(const CLI::App& app, const CLI::ParseError& e, const std::string& tool) {
  if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all
  std::cerr << tool << ": " << cli_message(e) << "\n";
  return kExitInput;
}

}  // namespace taifun
