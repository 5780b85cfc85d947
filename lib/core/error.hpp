#pragma once
// The one error type of the library (PDAL style): thrown with context, caught once in a
// tool's main and mapped to an exit code. An error is structured (kind, subject, location,
// reason) so that a caller that knows more (the file and line a value came from, the grid point
// being computed) adds it without parsing the message. what() reads
// "file:line: subject: reason" (each part only when known), so that a tool prints
// "tool: file:line: subject: reason" on one line.
#include <stdexcept>
#include <string>
#include <utility>

namespace taifun {

enum class ErrorKind {
  Usage,    // bad command line
  Input,    // bad input file or parameter value (names file, line, identifier, rule)
  Io,       // file system / HDF5 failure
  Numeric,  // a numerical procedure could not do its job (exit code kExitNumeric)
  Internal  // a bug
};

// Where the offending value was written: a file and, for text inputs, a 1-based line
// (0: the whole file, or a file without lines such as an HDF5 file).
struct SourceLocation {
  std::string file;
  int line = 0;

  bool empty() const noexcept { return file.empty(); }
  std::string str() const { return line > 0 ? file + ":" + std::to_string(line) : file; }
};

class Error : public std::runtime_error {
 public:
  // subject: the identifier, option or object the error is about ("Mach number", "--bc",
  // "run.h5:/history/q"); may be empty. reason: the rule broken or what failed
  // ("must be >= 1 (got 0.5)").
  Error(ErrorKind kind, std::string subject, std::string reason, SourceLocation where = {})
      : std::runtime_error(compose(subject, reason, where)),
        kind_(kind),
        subject_(std::move(subject)),
        reason_(std::move(reason)),
        where_(std::move(where)) {}

  ErrorKind kind() const noexcept { return kind_; }
  const std::string& subject() const noexcept { return subject_; }
  const std::string& reason() const noexcept { return reason_; }
  const SourceLocation& location() const noexcept { return where_; }

  // The same error with a location attached (kept if it already has one: the innermost
  // reader knows best where a value came from).
  Error located(SourceLocation where) const {
    return where_.empty() ? Error(kind_, subject_, reason_, std::move(where)) : *this;
  }
  // The same error about a larger subject: "point 3 (Lambda=100)" + "Mach number" reads
  // "point 3 (Lambda=100): Mach number: ...". The location is kept.
  Error within(const std::string& outer) const {
    return Error(kind_, subject_.empty() ? outer : outer + ": " + subject_, reason_, where_);
  }

 private:
  static std::string compose(const std::string& subject, const std::string& reason,
                             const SourceLocation& where) {
    std::string m = where.empty() ? std::string() : where.str() + ": ";
    if (!subject.empty()) m += subject + (reason.empty() ? "" : ": ");
    return m + reason;
  }

  ErrorKind kind_;
  std::string subject_;
  std::string reason_;
  SourceLocation where_;
};

// Exit codes shared by every tool (documented in README.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInput = 1;     // usage or input error: nothing was computed
inline constexpr int kExitIo = 2;        // I/O error
inline constexpr int kExitDiverged = 3;  // the run diverged; the history so far is kept
inline constexpr int kExitInternal = 4;  // a bug
inline constexpr int kExitNotConverged = 5;  // a critical-value search did not converge
inline constexpr int kExitNumeric = 6;  // a numerical procedure failed (singular system, ...)

inline int exit_code(ErrorKind k) {
  switch (k) {
    case ErrorKind::Usage:
    case ErrorKind::Input:
      return kExitInput;
    case ErrorKind::Io:
      return kExitIo;
    case ErrorKind::Numeric:
      return kExitNumeric;
    case ErrorKind::Internal:
      return kExitInternal;
  }
  return kExitInternal;
}

}  // namespace taifun
