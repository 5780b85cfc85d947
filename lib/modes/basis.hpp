#pragma once
// The modal basis of a panel, stated once: the edge condition, the aspect ratio and the numbers
// of streamwise and spanwise modes. Every spec that is defined on the modes embeds it (as its
// base): the plate (structure::PlateSpec), the potential-flow kernels (aero::AdmittanceSpec),
// the surface grid (surface::SurfaceSpec) and what a history says of its model
// (io::HistoryModel). Mode k (0-based) is (m, n) = (k % modes_x + 1, k / modes_x + 1): the
// streamwise index fastest.
//
// Identity fields. A spec whose value is cached or stored (the admittance table, the kernel
// transform) lists its defining fields once, as SpecField<Spec> (name, label, role and the
// member); the cache key text, the mismatch message, the file attributes and the in-memory
// key are generated from that list (aero/potential/admittance.hpp, io/admittance_file.cpp,
// io/transform_file.cpp, stability/boundary.cpp). The basis contributes its four fields
// (basis_fields). A field added to a spec but not to its list is a compile error: each list
// is checked against the spec's member count (field_count, static_assert next to the list).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "modes/edge.hpp"

namespace taifun::modes {

struct Basis {
  Edge edges = Edge::Pinned;  // out-of-plane edge condition (all four edges)
  double aspect_ratio = 0.0;  // r = a/b; exactly 0: the 2-D panel (one spanwise function Y = 1)
  int modes_x = 1;            // streamwise functions X_m, m = 1..modes_x
  int modes_y = 1;            // spanwise functions Y_n, n = 1..modes_y (1 for the 2-D panel)
  // Rotational edge stiffness of Edge::Elastic (0 otherwise), non-dimensional per edge pair with
  // the length across it: stiffness_x = K_r a / D (edges xi = 0, 1), stiffness_y = K_r b / D
  // (edges eta = 0, 1; unused by the 2-D panel). 0 is pinned; docs/structure.md.
  double stiffness_x = 0.0;
  double stiffness_y = 0.0;

  int size() const { return modes_x * modes_y; }  // modes N = modes_x modes_y
  int m_of(int k) const { return k % modes_x + 1; }  // streamwise index of mode k (0-based k)
  int n_of(int k) const { return k / modes_x + 1; }  // spanwise index of mode k
  const Basis& basis() const { return *this; }
  // Error(Input, "<field>", "<rule> (got <value>)"): modes_x in 1..kMaxStreamwiseModes,
  // modes_y in 1..kMaxSpanwiseModes, aspect_ratio finite and >= 0, modes_y = 1 when it is 0.
  void validate() const;
  friend bool operator==(const Basis&, const Basis&) = default;
};

// ---- Identity fields of a spec.

// How a field takes part in a spec's identity. Identity: two specs that differ in it describe
// different physics (a table of one never serves the other: the mismatch message names it, the
// in-memory transform key holds it). Resolution: how finely the same physics is sampled (ds,
// the step count): part of the cache key text, but a run may interpolate a table of another
// resolution.
enum class FieldRole { Identity, Resolution };

template <class S>
struct SpecField {
  const char* name;   // the key text's "name=" and the HDF5 attribute (schemas/*.json)
  const char* label;  // in messages: "Mach number 1.2 in the table, 1.35 in the case"
  FieldRole role;
  std::variant<double S::*, int S::*, Edge S::*> member;
  // A field that exists only for some values of the others (the edge stiffness: elastic edges):
  // its value 0 is left out of the key text and the file attributes, and a missing attribute
  // reads as 0, so that the keys and files of every other case are what they always were.
  bool omitted_when_zero = false;
};

// The four fields of the basis as fields of a spec S derived from Basis. The names are the
// files' attribute names (nx, ny: mode counts, as schemas/admittance.json has always had them).
template <class S>
std::vector<SpecField<S>> basis_fields() {
  static_assert(std::is_base_of_v<Basis, S>);
  return {{"aspect_ratio", "aspect ratio", FieldRole::Identity, static_cast<double S::*>(&Basis::aspect_ratio)},
          {"edges", "edges", FieldRole::Identity, static_cast<Edge S::*>(&Basis::edges)},
          {"nx", "modes in x", FieldRole::Identity, static_cast<int S::*>(&Basis::modes_x)},
          {"ny", "modes in y", FieldRole::Identity, static_cast<int S::*>(&Basis::modes_y)},
          {"stiffness_x", "edge stiffness x", FieldRole::Identity,
           static_cast<double S::*>(&Basis::stiffness_x), true},
          {"stiffness_y", "edge stiffness y", FieldRole::Identity,
           static_cast<double S::*>(&Basis::stiffness_y), true}};
}

// Whether field f of s is left out (omitted_when_zero and 0).
template <class S>
bool field_omitted(const SpecField<S>& f, const S& s) {
  if (!f.omitted_when_zero) return false;
  return std::visit(
      [&](auto m) {
        using T = std::remove_cvref_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>)
          return s.*m == 0;
        else
          return false;
      },
      f.member);
}

// The value of a field as the key text writes it: reals with {:.17g} (round trip; -0 as 0),
// integers in decimal, an edge condition as its word.
template <class S>
std::string field_text(const SpecField<S>& f, const S& s) {
  return std::visit(
      [&](auto m) -> std::string {
        using T = std::remove_cvref_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, double>)
          return fmt::format("{:.17g}", s.*m == 0.0 ? 0.0 : s.*m);
        else if constexpr (std::is_same_v<T, int>)
          return fmt::format("{}", s.*m);
        else
          return std::string(to_string(s.*m));
      },
      f.member);
}

// "name=value\n" for every field of `fields` with one of `roles` (in list order).
template <class S>
std::string fields_text(const std::vector<SpecField<S>>& fields, const S& s,
                        std::initializer_list<FieldRole> roles = {FieldRole::Identity,
                                                                  FieldRole::Resolution}) {
  std::string t;
  for (const SpecField<S>& f : fields)
    for (FieldRole r : roles)
      if (f.role == r && !field_omitted(f, s)) t += std::string(f.name) + "=" + field_text(f, s) + "\n";
  return t;
}

// The identity fields in which `a` and `b` differ, "<label> <a> in <a_name>, <b> in <b_name>",
// joined by "; " ("" when none). Reals compare to 1e-12 relative.
template <class S>
std::string fields_mismatch(const std::vector<SpecField<S>>& fields, const S& a,
                            std::string_view a_name, const S& b, std::string_view b_name) {
  std::string out;
  for (const SpecField<S>& f : fields) {
    if (f.role != FieldRole::Identity) continue;
    const bool same = std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(a.*m)>;
          if constexpr (std::is_same_v<T, double>)
            return a.*m == b.*m ||
                   std::abs(a.*m - b.*m) <= 1e-12 * std::max(std::abs(a.*m), std::abs(b.*m));
          else
            return a.*m == b.*m;
        },
        f.member);
    if (same) continue;
    if (!out.empty()) out += "; ";
    auto shown = [&](const S& s) {
      return std::visit(
          [&](auto m) -> std::string {
            using T = std::remove_cvref_t<decltype(s.*m)>;
            if constexpr (std::is_same_v<T, double>)
              return fmt::format("{}", s.*m);
            else
              return field_text(f, s);
          },
          f.member);
    };
    out += fmt::format("{} {} in {}, {} in {}", f.label, shown(a), a_name, shown(b), b_name);
  }
  return out;
}

// ---- Member count of an aggregate (its direct base counts as one), for the static_assert
// that holds each field list complete.
namespace detail {
struct AnyMember {
  template <class T>
  constexpr operator T() const noexcept;  // never defined: used in unevaluated contexts only
};
template <class S, class... A>
constexpr std::size_t count_members() {
  if constexpr (requires { S{A{}..., AnyMember{}}; })
    return count_members<S, A..., AnyMember>();
  else
    return sizeof...(A);
}
}  // namespace detail

// Initializers an aggregate S takes: its bases and its direct members.
template <class S>
constexpr std::size_t field_count() {
  static_assert(std::is_aggregate_v<S>, "field_count needs an aggregate");
  return detail::count_members<S>();
}

}  // namespace taifun::modes
