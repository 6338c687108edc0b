#pragma once
// The kinds of failure (see README): bad input is an InputError at set-up, before any step; a
// recoverable numerical failure cuts the step (the solvers handle it); an output that cannot be
// written is an OutputError; a programming error asserts.
#include <stdexcept>
#include <string>

namespace quicksand {

// Exit code of a run refused for bad input.
inline constexpr int input_error_exit_code = 2;

struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based; 0 when the problem is not at one place in the file
  int column = 0;  // 1-based
};

// "file:line:col [table.key] value: problem. Allowed: ... Did you mean "x"?"
// A file of the run's outputs could not be written or replaced (a full disk, a directory removed
// or made read-only while the run lasts); what() names the file and the system's reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, std::string key, std::string value, std::string problem,
             std::string allowed, std::string suggestion = "");
  SourceLocation where;
  std::string key, value, problem, allowed, suggestion;
};

}  // namespace quicksand
