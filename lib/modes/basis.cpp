#include "modes/basis.hpp"

#include "core/error.hpp"
#include "modes/beam_functions.hpp"
#include "modes/limits.hpp"

namespace taifun::modes {

void Basis::validate() const {
  auto bad = [](const char* field, const std::string& rule) {
    throw Error(ErrorKind::Input, field, rule);
  };
  if (modes_x < 1 || modes_x > kMaxStreamwiseModes)
    bad("modes_x", fmt::format("must be >= 1 and <= {} (got {})", kMaxStreamwiseModes, modes_x));
  if (modes_y < 1 || modes_y > kMaxSpanwiseModes)
    bad("modes_y", fmt::format("must be >= 1 and <= {} (got {})", kMaxSpanwiseModes, modes_y));
  if (!(std::isfinite(aspect_ratio) && aspect_ratio >= 0))
    bad("aspect_ratio", fmt::format("must be finite and >= 0 (got {})", aspect_ratio));
  if (aspect_ratio == 0 && modes_y != 1)
    bad("modes_y", fmt::format("must be 1 for the 2-D panel (aspect_ratio = 0) (got {})", modes_y));
  if (!parse_edge(to_string(edges)))
    bad("edges", fmt::format("must be {} (got {})", edge_words(), static_cast<int>(edges)));
  for (const auto& [field, k] : {std::pair{"stiffness_x", stiffness_x}, {"stiffness_y", stiffness_y}}) {
    if (!(std::isfinite(k) && k >= 0))
      bad(field, fmt::format("the rotational edge stiffness must be finite and >= 0 (got {})", k));
    if (edges != Edge::Elastic && k != 0)
      bad(field, fmt::format("is the stiffness of elastic edges; the edges are {} (got {})",
                             to_string(edges), k));
  }
  if (edges == Edge::Elastic) {
    if (modes_x > kMaxElasticModes)
      bad("modes_x", fmt::format("elastic edges have at most {} functions per direction (got {})",
                                 kMaxElasticModes, modes_x));
    if (modes_y > kMaxElasticModes)
      bad("modes_y", fmt::format("elastic edges have at most {} functions per direction (got {})",
                                 kMaxElasticModes, modes_y));
  }
}

Family family_x(const Basis& b) { return family(b.edges, b.stiffness_x); }

Family family_y(const Basis& b) {
  return b.aspect_ratio == 0.0 ? Family::Unit : family(b.edges, b.stiffness_y);
}

}  // namespace taifun::modes
