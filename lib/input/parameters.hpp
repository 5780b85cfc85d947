#pragma once
// The parsed legacy input file: one value per identifier of the registry, with its raw text,
// where it came from (file line, default, --set, parameter study) and the diagnostics of the
// parse. Grammar (thesis section 4.3, docs/input.md):
//   - "Identifier = value" or "Identifier : value" at the start of a line (leading blanks
//     allowed); every other line is free text;
//   - identifiers match case-insensitively, runs of blanks count as one blank;
//   - the last valid occurrence wins (a note names both lines); an invalid value is recorded
//     as an error diagnostic (the tools stop on it unless --lenient, input/load_case.hpp);
//   - a missing identifier takes its default.
// Diagnostics quote at most kEchoLimit characters of what was read, and only the value of a
// known identifier or a typed identifier close to a known one: reading a file that is not an
// input file (a binary, /etc/shadow) never echoes its lines.
#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>
#include <vector>

#include "input/registry.hpp"

namespace taifun::input {

enum class Level { Warning, Error, Note };

// What a diagnostic is about; load_case decides per kind what stops a run (--lenient, --strict).
enum class Kind {
  Value,              // the value of a known identifier is invalid (Level::Error)
  UnknownIdentifier,  // an assignment to an unknown identifier close to a known one (Warning)
  NoSeparator,        // a known identifier and a value without '=' or ':' (Warning)
  Duplicate,          // an identifier given again; the later line wins (Note)
  Ignored,            // a value given for something that does not exist in the case (Warning;
                      // an alert: it changes the answer, so -q never hides it)
  Other               // anything else (case-building warnings)
};

// Longest text of the file quoted in a diagnostic; longer text is cut and ends in "...".
inline constexpr std::size_t kEchoLimit = 40;
// 'text' quoted for a diagnostic: at most kEchoLimit bytes (cut at a UTF-8 boundary, then
// "..."), control and non-UTF-8-lead bytes shown as '?'.
std::string echo(std::string_view text);

struct Diagnostic {
  Level level = Level::Error;
  std::string file;        // input file name as given, "--set" for overrides
  int line = 0;            // 1-based, 0 when not tied to a line
  std::string identifier;  // as typed (unknown identifiers) or as printed (known ones)
  std::string message;     // the rule, e.g. "'twelve' is not an integer"
  // "case.inp:42: Number of modes: 'twelve' is not an integer" (errors) and
  // "case.inp:7: warning: Mach nummber: unknown identifier, did you mean 'Mach number'?"
  std::string to_string() const;
  // As to_string without the level: "case.inp:7: Mach nummber: unknown identifier, ...".
  std::string located() const;
  Kind kind = Kind::Other;
};

enum class Source { Default, File, Override, Study };
// "default", "file", "--set", "study".
std::string_view to_string(Source source);

using Value = std::variant<double, int, bool, std::string>;

struct Entry {
  const ParameterSpec* spec = nullptr;
  std::string identifier;  // as printed, with the index for indexed ones: "Initial displ. (3)"
  int index = 0;           // k of an indexed identifier, 0 otherwise
  Value value;             // Real: double, Int: int, Bool: bool, String/Choice/Identifier: string
  std::string raw;         // value text as written (or the default text)
  Source source = Source::Default;
  std::string file;  // file of the accepted occurrence ("" for defaults)
  int line = 0;      // line of the accepted occurrence (0 for defaults and overrides)

  double number() const;  // Real or Int as double; Error(Internal) otherwise
  // Canonical text of the value: "1.35", "12", ".true.", "'clamped'", "Lambda".
  std::string value_text() const;
};

class ParameterSet {
 public:
  // Every non-indexed identifier at its default; no indexed entries.
  ParameterSet();

  // Parses the text of an input file; `file` names it in diagnostics.
  static ParameterSet parse(std::string_view text, std::string file = "<input>");
  // Reads and parses a file. Throws Error(Io) when it cannot be read.
  static ParameterSet parse_file(const std::string& path);

  // One "Identifier = value" line from the command line (--set), same grammar. An unknown
  // identifier, a line that is not an assignment or an invalid value throws Error(Input).
  void apply_override(std::string_view line);

  // Sets a numeric identifier (parameter iteration / critical-value adjustment), e.g.
  // set_number("Lambda", 255). Throws Error(Input) naming the identifier when it is unknown,
  // not numeric, or an Int identifier and value is not integral.
  void set_number(std::string_view identifier, double value);

  // Look-up by identifier as typed ("mach number", "Initial displ.(3)"). nullptr when unknown
  // or when an indexed identifier was never set.
  const Entry* find(std::string_view identifier) const;
  // As find, but unknown identifiers throw Error(Input); unset indexed identifiers yield their
  // default. The typed getters throw Error(Internal) on a type mismatch.
  Entry get(std::string_view identifier) const;
  double real(std::string_view identifier) const;
  int integer(std::string_view identifier) const;
  bool flag(std::string_view identifier) const;
  std::string text(std::string_view identifier) const;  // String, Choice, Identifier

  // The entries that were set for an indexed identifier, sorted by k.
  std::vector<const Entry*> indexed(std::string_view identifier) const;

  // All entries: registry order, indexed entries after their spec sorted by k.
  std::vector<const Entry*> entries() const;

  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  bool has_errors() const;
  const std::string& file() const { return file_; }
  // Lines of the file that assign a known identifier (valid or not): 0 for a file that is not a
  // TAIFUN input file (empty, binary, UTF-16, CR-only line ends).
  int recognised_lines() const { return recognised_; }

  // The log text: values found, set on the command line or by a study, defaulted, rejected,
  // and the warnings.
  std::string report() const;

 private:
  Entry& slot(const ParameterSpec& spec, int index);
  void accept_line(std::string_view line, const std::string& file, int line_no, bool strict);

  std::vector<Entry> entries_;
  std::unordered_map<std::string, std::size_t> by_key_;  // normalised identifier -> entry
  std::vector<Diagnostic> diagnostics_;
  std::string file_;
  int recognised_ = 0;
};

// Converts value text to a value of a spec's type. Returns the error rule ("not an integer
// (got 'x')") in `error` and false when invalid. Exposed for tests and tools.
bool parse_value(const ParameterSpec& spec, std::string_view text, Value& value,
                 std::string& error);

}  // namespace taifun::input
