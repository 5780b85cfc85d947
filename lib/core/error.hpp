#pragma once
// The one error type of the library (PDAL style): thrown with context, caught once in a
// tool's main and mapped to an exit code. Messages read "what: why" so that a tool prints
// "tool: what: why" on one line.
#include <stdexcept>
#include <string>

namespace taifun {

enum class ErrorKind {
  Usage,    // bad command line
  Input,    // bad input file or parameter value (names file, line, identifier, rule)
  Io,       // file system / HDF5 failure
  Numeric,  // a numerical procedure could not do its job
  Internal  // a bug
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& what, const std::string& why)
      : std::runtime_error(what.empty() ? why : what + ": " + why), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

// Exit codes shared by every tool (documented in README.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInput = 1;     // usage or input error: nothing was computed
inline constexpr int kExitIo = 2;        // I/O error
inline constexpr int kExitDiverged = 3;  // the run diverged; the history so far is kept
inline constexpr int kExitInternal = 4;
inline constexpr int kExitNotConverged = 5;  // a critical-value search did not converge

inline int exit_code(ErrorKind k) {
  switch (k) {
    case ErrorKind::Usage:
    case ErrorKind::Input:
      return kExitInput;
    case ErrorKind::Io:
      return kExitIo;
    case ErrorKind::Numeric:
    case ErrorKind::Internal:
      return kExitInternal;
  }
  return kExitInternal;
}

}  // namespace taifun
