#pragma once
// A number in a printf format ("%.3g", "%g"), for messages, progress lines and summaries.
#include <cstdio>
#include <string>

namespace quicksand {

inline std::string formatted(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace quicksand
