#pragma once
/// @file jsonNesting.h
/// How deep JSON text nests, found before a parser recurses into it (a file nested 80,000
/// levels deep overflowed the stack of a recursive parser).

#include <cstddef>
#include <string_view>

namespace rigbench {

/// Offset of the first '{' or '[' (outside JSON strings) that opens level `limit` + 1, or
/// std::string_view::npos when the text nests at most `limit` levels. Text, not a parse: it
/// runs in one pass over any input, valid JSON or not.
inline std::size_t firstDeeperThan(std::string_view text, int limit) noexcept {
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        inString = false;
      }
    } else if (c == '"') {
      inString = true;
    } else if (c == '{' || c == '[') {
      if (++depth > limit) return i;
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return std::string_view::npos;
}

}  // namespace rigbench
