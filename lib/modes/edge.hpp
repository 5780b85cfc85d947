#pragma once
// The out-of-plane edge condition of the panel (all four edges alike, thesis 3.2): the one
// enumeration of it in TAIFUN. The input file's `Boundary constraints`, the plate model, the
// potential-flow kernels, the admittance and surface files and taifun-admittance --bc all use
// this type and these words. Adding a condition: docs/contributing.md.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace taifun::modes {

enum class Edge {
  Pinned,  // simply supported: w = w'' = 0 (eq. 3.10)
  Clamped,  // built in: w = w' = 0 (eq. 3.12)
  Elastic   // rotational springs: w = 0, D w_nn = -+ K_r w_n (docs/structure.md); the stiffness
            // per edge pair is the basis's (modes::Basis::stiffness_x, stiffness_y)
};

// Every value, in the order the registry lists the words.
inline constexpr std::array<Edge, 3> kEdges = {Edge::Clamped, Edge::Elastic, Edge::Pinned};

// The word of the input file and of every file attribute. No default branch: -Wswitch (an
// error under TAIFUN_WERROR) names a value added to Edge and not handled here.
constexpr std::string_view to_string(Edge e) {
  switch (e) {
    case Edge::Pinned:
      return "pinned";
    case Edge::Clamped:
      return "clamped";
    case Edge::Elastic:
      return "elastic";
  }
  return {};  // not reached for a valid value
}

// The value of a word ("pinned", "clamped", "elastic"; exact, lower case); nullopt for any other text.
constexpr std::optional<Edge> parse_edge(std::string_view word) {
  for (Edge e : kEdges)
    if (to_string(e) == word) return e;
  return std::nullopt;
}

// "'clamped', 'elastic' or 'pinned'": the words for an error message's rule.
inline std::string edge_words() {
  std::string out;
  for (std::size_t i = 0; i < kEdges.size(); ++i) {
    if (i > 0) out.append(i + 1 == kEdges.size() ? " or " : ", ");
    out.push_back('\'');
    out.append(to_string(kEdges[i]));
    out.push_back('\'');
  }
  return out;
}

}  // namespace taifun::modes
