// libFuzzer harness: a legacy input file loaded as every tool loads a case
// (input::load_case_text: parse, the diagnostics policy, the output-only refusal, the case
// builder, the resource estimate; then input::report_input, the report and every diagnostic),
// under the policy the input's size picks: size % 3 = 0 default, 1 --lenient (a case built
// despite rejected values), 2 --strict. The log goes nowhere (std::cerr muted: the tools'
// alerts and errors reach stderr even with -q).
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <streambuf>
#include <string>

#include "core/log.hpp"
#include "fuzz_util.hpp"
#include "input/config.hpp"
#include "input/load_case.hpp"

namespace {

class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c == traits_type::eof() ? 0 : c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Never destroyed: std::ios_base::Init's destructor flushes std::cerr after every
  // function-local static is gone, so a destroyed buffer here is a use after destruction.
  static NullBuffer& null = *new NullBuffer;
  static std::streambuf* const muted = std::cerr.rdbuf(&null);
  (void)muted;
  namespace in = taifun::input;
  taifun::fuzz::expect_clean([&] {
    in::LoadOptions o;
    o.lenient = size % 3 == 1;
    o.strict = size % 3 == 2;
    o.check_resources = true;
    taifun::Log log("fuzz", false);
    const in::LoadedCase l =
        in::load_case_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.inp", o,
                           log);
    in::report_input(l, o, log, true);
    for (const auto& d : l.provenance.parameters.diagnostics()) (void)d.to_string();
    (void)l.config.derived.size();
  });
  return 0;
}
