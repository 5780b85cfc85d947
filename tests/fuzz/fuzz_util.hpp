#pragma once
// Shared by the fuzz harnesses: what counts as a finding. A taifun::Error of kind Usage, Input,
// Io or Numeric is the tools' normal answer to bad input (exit 1/2/3); an Error(Internal), any
// other exception or a signal is a bug (the tools would exit 4 "internal error" or crash), so
// it aborts and libFuzzer (or the replay test) reports it.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "core/error.hpp"
#include "core/limits.hpp"

namespace taifun::fuzz {

// The readers' memory rule at 256 MiB (the tools' default is 4 GiB; scripts/fuzz.sh gives
// libFuzzer -malloc_limit_mb=1024): a file that declares more is refused as the tools refuse it
// above --max-memory, and is no finding.
inline void bound_reads() {
  static const bool once = [] {
    ResourceLimits l;
    l.max_memory_bytes = 256.0 * 1024 * 1024;
    set_process_limits(l);
    return true;
  }();
  (void)once;
}

template <class Fn>
void expect_clean(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::Internal) {
      std::fprintf(stderr, "fuzz: internal error: %s\n", e.what());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: unexpected exception: %s\n", e.what());
    std::abort();
  }
}

}  // namespace taifun::fuzz
