#pragma once
// Run the `quicksand` executable as a user would, capturing its exit code, stdout and stderr.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace quicksand::testing {

struct ProgramResult {
  int exit_code;
  std::string out;
  std::string err;
};

// A scene file's text with its output.directory set to `directory`.
inline std::string with_output_directory(const std::string& scene_text, const std::filesystem::path& directory) {
  return std::regex_replace(scene_text, std::regex(R"(\ndirectory = [^\n]*)"), "\ndirectory = \"" + directory.generic_string() + "\"");
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// `arguments` is passed to the shell as written (quote what needs it).
inline ProgramResult run_quicksand(const std::string& arguments, const std::filesystem::path& working_directory = {}) {
  static int calls = 0;
  const auto base = std::filesystem::temp_directory_path() /
                    ("quicksand_test_" + std::to_string(::getpid()) + "_" + std::to_string(++calls));
  const std::string out = base.string() + ".out", err = base.string() + ".err";
  std::string command = std::string("\"") + QUICKSAND_EXECUTABLE + "\" " + arguments + " >" + out + " 2>" + err + " </dev/null";
  if (!working_directory.empty()) command = "cd \"" + working_directory.string() + "\" && " + command;
  const int status = std::system(command.c_str());
  ProgramResult result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

}  // namespace quicksand::testing
