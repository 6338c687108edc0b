#include "quicksand/errors.hpp"

#include <cstdio>

namespace quicksand {
namespace {

// Text on one line: control characters (a newline inside a string value, or inside a name the
// message repeats among the allowed ones) written as escapes.
std::string one_line(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (static_cast<unsigned char>(c) < 0x20 || c == '\x7f') {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(c));
      out += escaped;
    } else {
      out += c;
    }
  }
  return out;
}

std::string format(const SourceLocation& where, const std::string& key, const std::string& value,
                   const std::string& problem, const std::string& allowed, const std::string& suggestion) {
  std::string text = one_line(where.file);
  if (where.line > 0) {
    text.append(":").append(std::to_string(where.line));
    text.append(":").append(std::to_string(where.column));
  }
  if (!key.empty()) text += " [" + one_line(key) + "]";
  // The value as the file holds it, but on one line.
  if (!value.empty()) text += " " + one_line(value);
  text += ": " + one_line(problem) + ".";
  if (!allowed.empty()) text += " Allowed: " + one_line(allowed) + ".";
  if (!suggestion.empty()) text += " Did you mean \"" + one_line(suggestion) + "\"?";
  return text;
}

}  // namespace

InputError::InputError(SourceLocation where_, std::string key_, std::string value_, std::string problem_,
                       std::string allowed_, std::string suggestion_)
    : std::runtime_error(format(where_, key_, value_, problem_, allowed_, suggestion_)),
      where(std::move(where_)), key(std::move(key_)), value(std::move(value_)), problem(std::move(problem_)),
      allowed(std::move(allowed_)), suggestion(std::move(suggestion_)) {}

}  // namespace quicksand
