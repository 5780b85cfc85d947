#include "modes/basis.hpp"

#include "core/error.hpp"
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
}

}  // namespace taifun::modes
