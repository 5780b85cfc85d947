#pragma once
// The input-policy flags every tool that reads a case file declares the same way (load_case.hpp
// applies them). Header only: the library itself does not depend on CLI11, the tools include this.
#include <CLI/CLI.hpp>

#include "input/load_case.hpp"

namespace taifun::input {

inline void add_input_policy_flags(CLI::App& app, LoadOptions& load) {
  app.add_flag("--lenient", load.lenient,
               "input file, legacy rule: a value that does not parse is warned about and ignored "
               "(its default is used) instead of an error");
  app.add_flag("--strict", load.strict,
               "input file: identifier typos and 'Identifier value' lines without '=' are errors");
}

}  // namespace taifun::input
