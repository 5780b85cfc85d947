#pragma once
// The resource rule every tool follows (README "Resources"): a tool refuses, before any work,
// what would need more than these limits (exit 1, naming what to lower), and the readers
// refuse to allocate more than max_memory_bytes for one dataset or one input. The limits are
// the options --max-steps, --max-memory, --max-output-bytes (and --max-runs of taifun-run),
// declared by Tool::add_resource_options (core/tool.hpp), which also makes them the process's
// limits below before the tool's body runs. The defaults are far above the thesis cases, the
// examples and the test suite (the largest thesis run: 12 modes, Delta tau = 2e-5, Max tau = 10,
// 5e5 steps, ~0.2 GB).
#include <cstdint>
#include <string>

namespace taifun {

struct ResourceLimits {
  double max_steps = 1e9;                               // time steps of one run
  double max_output_bytes = 16.0 * 1024 * 1024 * 1024;  // history + surface, all runs
  double max_memory_bytes = 4.0 * 1024 * 1024 * 1024;   // of one run, one read
  double max_runs = 1000;                               // runs of a parameter iteration
};

// The limits of this process (defaults until a tool sets them). Thread-safe.
ResourceLimits process_limits();
void set_process_limits(const ResourceLimits& limits);

// The cap on reading a text input file (a case, a trajectory): 64 MiB, or the positive integer
// of bytes in TAIFUN_INPUT_MAX_BYTES (Error(Usage) for anything else).
inline constexpr std::uint64_t kDefaultInputMaxBytes = std::uint64_t{64} << 20;
std::uint64_t input_max_bytes();

// Reads a text input file named by the user, up to input_max_bytes(): a regular file, a pipe
// or a FIFO (opened and read inside a BlockingWait: the first signal ends a wait for a writer).
// Error(Io, path, ...) when it does not exist, cannot be read or is a directory; Error(Input,
// path, "larger than ... (TAIFUN_INPUT_MAX_BYTES)") above the cap (/dev/zero, a 50 GB file), so
// nothing beyond the cap is ever allocated. `what` names the file kind ("input file").
std::string read_text_file(const std::string& path, const std::string& what);

// "1.5 GiB", "312 MiB", "640 B".
std::string format_bytes(double bytes);

// The one message of running out of memory (a std::bad_alloc caught by a tool): a resource
// error, exit 1, naming what to lower.
std::string out_of_memory_message();

}  // namespace taifun
