#include "quicksand/errors.hpp"

#include <cstdio>

namespace quicksand {
namespace {

std::string format(const SourceLocation& where, const std::string& key, const std::string& value,
                   const std::string& problem, const std::string& allowed, const std::string& suggestion) {
  std::string text = where.file;
  if (where.line > 0) {
    text.append(":").append(std::to_string(where.line));
    text.append(":").append(std::to_string(where.column));
  }
  if (!key.empty()) text += " [" + key + "]";
  // A value as the file holds it, but on one line: control characters (a newline inside a
  // string) are written as escapes, so that the message stays one line.
  if (!value.empty()) {
    text += " ";
    for (const char c : value) {
      if (c == '\n') text += "\\n";
      else if (c == '\r') text += "\\r";
      else if (c == '\t') text += "\\t";
      else if (static_cast<unsigned char>(c) < 0x20) {
        char escaped[8];
        std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(c));
        text += escaped;
      } else {
        text += c;
      }
    }
  }
  text += ": " + problem + ".";
  if (!allowed.empty()) text += " Allowed: " + allowed + ".";
  if (!suggestion.empty()) text += " Did you mean \"" + suggestion + "\"?";
  return text;
}

}  // namespace

InputError::InputError(SourceLocation where_, std::string key_, std::string value_, std::string problem_,
                       std::string allowed_, std::string suggestion_)
    : std::runtime_error(format(where_, key_, value_, problem_, allowed_, suggestion_)),
      where(std::move(where_)), key(std::move(key_)), value(std::move(value_)), problem(std::move(problem_)),
      allowed(std::move(allowed_)), suggestion(std::move(suggestion_)) {}

}  // namespace quicksand
