#include "engine/core/json_depth.h"

#include <fmt/format.h>

#include "engine/core/errors.h"

namespace semrec {

void CheckJsonDepth(std::string_view text, const std::filesystem::path& source) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character cannot end the string
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw FormatError(source, fmt::format("JSON nested deeper than {} levels (at byte {})",
                                              kMaxJsonDepth, i));
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

}  // namespace semrec
