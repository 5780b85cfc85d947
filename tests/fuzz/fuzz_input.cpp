// libFuzzer harness: a legacy input file through the parser and the case builder, as every
// tool loads a case (ParameterSet::parse, the report, build_case_located).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.hpp"
#include "input/detail/case.hpp"
#include "input/parameters.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  taifun::fuzz::expect_clean([&] {
    const taifun::input::ParameterSet p = taifun::input::ParameterSet::parse(text, "fuzz.inp");
    (void)p.report();
    for (const auto& d : p.diagnostics()) (void)d.to_string();
    const taifun::input::Case c = taifun::input::build_case_located(p, "fuzz.inp");
    (void)c.derived_values();
  });
  return 0;
}
