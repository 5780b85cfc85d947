#pragma once
// The registry of every identifier of the legacy TAIFUN input file (thesis section 4.3 and
// appendix D). It is the one source of truth: the parser, the defaults, the report, the
// binding of each value to its Case field (build_case), the simple per-identifier rules and
// the identifier table of docs/input.md all come from this table.
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace taifun::input {

struct Case;   // input/case.hpp
struct Entry;  // input/parameters.hpp

enum class ValueType {
  Real,       // floating point, Fortran exponents (1.0d-3) accepted
  Int,        // integer
  Bool,       // .true./.false., true/false, T/F (any case)
  String,     // quoted ('..' or "..") or bare (trimmed)
  Choice,     // one of a fixed list of words, matched case-insensitively, stored canonically
  Identifier  // the name of a numeric identifier (iteration / adjustment parameter)
};

// "real", "int", "bool", "string", "choice", "identifier".
std::string_view to_string(ValueType type);

// How build_case takes an identifier's value into the Case: a setter of one Case field, or,
// for the values that only make sense together with others (indexed identifiers, the surface
// windows), the name of the build_case step that reads them.
struct Binding {
  std::string field;                           // the Case field set, e.g. "admittance.ds"
  void (*set)(Case&, const Entry&) = nullptr;  // writes the entry's value into the field
  // Reads the field back as a Value (parameters.hpp; tests; a Choice gives its word).
  std::variant<double, int, bool, std::string> (*get)(const Case&) = nullptr;
  std::string step;                  // set == nullptr: the step of build_case
  std::vector<std::string> choices;  // an enumeration field: the words of its values
};

// A rule that one identifier's value must satisfy whatever the other values are; build_case
// checks it before the cross-field steps. Messages: "must not be empty", "must be >= lo (got v)",
// "must be > lo (got v)", "must be >= lo and <= hi (got v)", "must be > lo and < hi (got v)".
struct Rule {
  enum Kind { None, NotEmpty, AtLeast, Greater, Between, Open };
  Kind kind = None;
  double lo = 0, hi = 0;
};

// The violation of `rule` by `entry` (the text after "<identifier>: "), empty when it holds.
std::string rule_violation(const Rule& rule, const Entry& entry);
// The rule in words for the docs: "not empty", ">= 1", "> 0", "1..64", "> -1 and < 0.5"; "" for
// None.
std::string to_string(const Rule& rule);

struct ParameterSpec {
  std::string identifier;            // exactly as printed; indexed entries end in "(k)"
  ValueType type;                    //
  std::string default_value;         // in input-file syntax, e.g. ".false.", "'clamped'", "0.001"
  std::string unit;                  // "-" for non-dimensional values
  std::string section;               // section of appendix D it belongs to
  std::string description;           // one line
  std::string maps_to;               // Case field and the part of the program that honours it
  Binding binding;                   // how build_case sets the Case field (maps_to names it)
  Rule rule;                         // the identifier's own rule (None: only cross-field rules)
  std::vector<std::string> choices;  // Choice: the canonical words (lower case)
  // Real: a word accepted instead of a number (Delta tau = 'auto'); the entry's value is then
  // that word (a std::string). Empty: numbers only.
  std::string word;
  bool indexed = false;              // Identifier "(k)", k = 1, 2, ...
  std::string key;                   // normalised identifier (without "(k)" when indexed)
};

// All entries, in appendix-D order (plus "Spanwise modes" and "Integration order").
const std::vector<ParameterSpec>& registry();

// Lower case, blanks trimmed, every run of blanks (space, tab) replaced by one space.
std::string normalize_identifier(std::string_view text);

// Levenshtein distance (insert, delete, substitute all cost 1).
std::size_t edit_distance(std::string_view a, std::string_view b);
// The same when it is <= limit, else limit + 1: only the band |i - j| <= limit of the table is
// computed, and the computation stops at a row whose band is all above the limit (Ukkonen), so
// a long or far text costs O(limit) per character instead of the whole table.
std::size_t edit_distance_within(std::string_view a, std::string_view b, std::size_t limit);

struct Lookup {
  const ParameterSpec* spec = nullptr;  // nullptr: unknown identifier
  int index = 0;                        // k of an indexed identifier, 0 otherwise
  bool bad_index = false;               // matched an indexed name but k is not an integer >= 1
};

// Finds an identifier as typed ("mach  NUMBER", "Initial displ.(3)", "Start surface plot (2)").
Lookup find_identifier(std::string_view text);

// The spec of a (non-indexed or indexed, without "(k)") identifier; throws
// Error(Internal) when unknown: for the library's own look-ups by name.
const ParameterSpec& spec(std::string_view identifier);

struct Suggestion {
  const ParameterSpec* spec = nullptr;  // nullptr when nothing is close enough
  std::size_t distance = 0;
};

// The known identifier nearest to an unknown one (normalised Levenshtein distance), returned
// only when distance <= max(2, 25% of the length of the known identifier).
Suggestion nearest_identifier(std::string_view text);

// The identifier of an indexed entry for index k: "Initial displ. (3)", "End surface plot(2)".
std::string indexed_identifier(const ParameterSpec& spec, int k);

// True for the identifiers that "Iteration parameter" and "Adjustment parameter" may name:
// the numeric (real or int), non-indexed identifiers of the two parameter-definition sections.
bool is_study_parameter(const ParameterSpec& spec);

// True for the settings that change only what is written or shown, never a result: the
// Output settings, the Surface deformations and the Plot options other than Plot points (the
// analysis point). A map's point key leaves them out; a file that sets nothing else is refused
// (load_case: it would run the all-default case).
bool output_only(const ParameterSpec& spec);

// The identifier table of docs/input.md (Markdown), generated from the registry.
std::string registry_markdown_table();

// Section names used in the registry.
inline constexpr std::string_view kSectionOutput = "Output settings";
inline constexpr std::string_view kSectionNonDimensional =
    "Parameter definitions (non-dimensional)";
inline constexpr std::string_view kSectionDimensioned = "Parameter definitions (dimensioned)";
inline constexpr std::string_view kSectionInitial = "Initial conditions of the modes";
inline constexpr std::string_view kSectionIteration = "Iteration";
inline constexpr std::string_view kSectionAnalysis = "Solution analysis";
inline constexpr std::string_view kSectionAdjustment = "Automatic identification of critical value";
inline constexpr std::string_view kSectionTrajectory = "Trajectory options";
inline constexpr std::string_view kSectionPlot = "Plot options";
inline constexpr std::string_view kSectionSurface = "Surface deformations";

}  // namespace taifun::input
