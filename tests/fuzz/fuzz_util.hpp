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
#include "h5/hdf5.hpp"

namespace taifun::fuzz {

// What one input may cost is bounded so that every harness runs at >= 1000 executions per
// second (docs/contributing.md "Fuzzing"): the readers' memory rule at `bytes` (the tools'
// default is 4 GiB; a file that declares more is refused as the tools refuse it above
// --max-memory, and is no finding), set once.
inline void bound_reads(double bytes) {
  static const bool once = [bytes] {
    ResourceLimits l;
    l.max_memory_bytes = bytes;
    set_process_limits(l);
    return true;
  }();
  (void)once;
}

// An HDF5 harness: the read bound above, and HDF5 reusing its freed memory
// (io::reuse_freed_memory: the metadata cache of every file opened was a fresh mmap).
inline void bound_hdf5(double bytes) {
  bound_reads(bytes);
  static const bool once = [] {
    io::reuse_freed_memory();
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
