#pragma once
// A spec's identity fields (modes/basis.hpp, SpecField) as HDF5 attributes: written and read
// from the one field list of the spec, so that a file kind cannot store, or read back, a
// different set of fields than the cache key text holds. Internal to io.
#include <fmt/format.h>

#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "core/error.hpp"
#include "h5/hdf5.hpp"
#include "modes/basis.hpp"

namespace taifun::io::detail {

// Every field as an attribute of `g` named after the field (real: double, int: int64, edge
// condition: its word); an omitted_when_zero field only when it is not 0 (and read as 0 when
// absent).
template <class S>
void write_spec_attributes(const Group& g, const std::vector<modes::SpecField<S>>& fields,
                           const S& s) {
  for (const modes::SpecField<S>& f : fields)
    if (!modes::field_omitted(f, s)) std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(s.*m)>;
          if constexpr (std::is_same_v<T, double>)
            g.set_double_attr(f.name, s.*m);
          else if constexpr (std::is_same_v<T, int>)
            g.set_int_attr(f.name, s.*m);
          else
            g.set_string_attr(f.name, modes::to_string(s.*m));
        },
        f.member);
}

// Reads every field of `fields` from the attributes of `g` into `s`. Error(Io, `where`, ...)
// naming the attribute when it is missing, an integer out of int's range or an unknown word.
template <class S>
void read_spec_attributes(const Group& g, const std::vector<modes::SpecField<S>>& fields, S& s,
                          const std::string& where) {
  for (const modes::SpecField<S>& f : fields) {
    if (!g.has_attr(f.name) && f.omitted_when_zero) {
      std::visit([&](auto m) { s.*m = {}; }, f.member);
      continue;
    }
    if (!g.has_attr(f.name))
      throw Error(ErrorKind::Io, where, fmt::format("missing attribute '{}'", f.name));
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(s.*m)>;
          if constexpr (std::is_same_v<T, double>) {
            s.*m = g.double_attr(f.name);
          } else if constexpr (std::is_same_v<T, int>) {
            const std::int64_t v = g.int_attr(f.name);
            if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
              throw Error(ErrorKind::Io, where, fmt::format("{} = {} out of range", f.name, v));
            s.*m = static_cast<int>(v);
          } else {
            const std::string word = g.string_attr(f.name);
            const auto e = modes::parse_edge(word);
            if (!e)
              throw Error(ErrorKind::Io, where,
                          fmt::format("{} = '{}' (expected {})", f.name, word, modes::edge_words()));
            s.*m = *e;
          }
        },
        f.member);
  }
}

}  // namespace taifun::io::detail
