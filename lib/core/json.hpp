#pragma once
// JSON documents (--json summaries, JSON attributes of the files) are built with nlohmann-json
// (Debian nlohmann-json3-dev) and written by this one function: insertion order kept
// (ordered_json), non-finite numbers as null (nlohmann's rule), and text that is not valid
// UTF-8 with U+FFFD in its place (the files' rule for raw input), so writing never throws.
#include <nlohmann/json.hpp>
#include <string>

namespace taifun {

using Json = nlohmann::ordered_json;

// Indented by `indent` blanks per level, or (indent < 0) on one line in the readable form
// {"key": value, "other": [1, 2]} (nlohmann's own one-line form has no blanks); every leaf
// (string escapes, numbers) is nlohmann's.
inline std::string json_text(const Json& j, int indent = -1) {
  if (indent >= 0) return j.dump(indent, ' ', false, Json::error_handler_t::replace);
  if (j.is_object()) {
    std::string s = "{";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      s += (first ? "" : ", ") + Json(it.key()).dump(-1, ' ', false, Json::error_handler_t::replace) +
           ": " + json_text(it.value());
      first = false;
    }
    return s + "}";
  }
  if (j.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + json_text(j[i]);
    return s + "]";
  }
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace taifun
