// `quicksand check` against a few thousand broken scenes: every example scene mutated as a user's
// typing or a bad script would (a line deleted or doubled; a number replaced by NaN, inf, a huge,
// tiny, zero or negative value, a string, an array or a boolean; a string replaced; an array a
// value shorter or longer; the file cut short; binary bytes; keys and arrays nested thousands
// deep). Each is accepted (exit 0) or refused (exit 2) with one line that names the file; never
// an exception out of the command, another exit code, or a crash. An accepted scene's printed
// resolved form is itself accepted and prints the same again.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../support/temporary_directory.hpp"
#include "../../src/cli/commands.hpp"

namespace fs = std::filesystem;

namespace {

struct CheckResult {
  int exit_code;
  std::string out, err;
};

CheckResult check(const fs::path& file) {
  std::ostringstream out, err;
  std::streambuf* const cout_buffer = std::cout.rdbuf(out.rdbuf());
  std::streambuf* const cerr_buffer = std::cerr.rdbuf(err.rdbuf());
  int code = -1;
  try {
    code = quicksand::cli::check_command({file.string()});
  } catch (const std::exception& e) {
    err << "an exception left the command: " << e.what();
    code = -2;
  }
  std::cout.rdbuf(cout_buffer);
  std::cerr.rdbuf(cerr_buffer);
  return {code, out.str(), err.str()};
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

// The resolved scene check printed: from its first key to the blank line before the physics.
std::string printed_scene(const std::string& out) {
  const std::size_t physics = out.find("# physics this scene switches on");
  std::string scene = out.substr(0, physics);
  return scene.substr(scene.find("\n\n") + 2);
}

class Mutator {
 public:
  explicit Mutator(unsigned seed) : random_(seed) {}

  std::string mutate(const std::string& text) {
    std::vector<std::string> lines = lines_of(text);
    switch (pick(9)) {
      case 0:  // a line deleted
        lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size())));
        return joined(lines);
      case 1: {  // a line doubled (a duplicated key or table)
        const std::size_t i = pick(lines.size());
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
        return joined(lines);
      }
      case 2:
      case 3:
      case 4: {  // a number replaced
        static const std::vector<std::string> replacements{"nan", "inf", "-inf", "1e300", "-1e300", "0", "0.0", "-1", "-0.5",
                                                           "1e-300", "1e10", "\"text\"", "[]", "[1.0, 2.0, 3.0, 4.0]", "true",
                                                           "{ model = \"x\" }", "2", "1e-9", "0.999999", "100000"};
        return replaced(text, std::regex(R"((-?[0-9]+\.?[0-9]*([eE][-+]?[0-9]+)?))"), replacements[pick(replacements.size())]);
      }
      case 5: {  // a string replaced
        static const std::vector<std::string> replacements{"\"\"", "\"bogus\"", "1.0", "\"x-\"", "\"\\u0000\"", "\"line\\nbreak\""};
        return replaced(text, std::regex(R"("[^"\n]*")"), replacements[pick(replacements.size())]);
      }
      case 6: {  // an inline array a value shorter or longer
        const std::regex array(R"(\[([^\[\]\n]*), ([^\[\]\n]*)\])");
        std::vector<std::smatch> found;
        for (auto it = std::sregex_iterator(text.begin(), text.end(), array); it != std::sregex_iterator(); ++it) found.push_back(*it);
        if (found.empty()) return text.substr(0, text.size() / 2);
        const std::smatch& m = found[pick(found.size())];
        const std::string changed = pick(2) ? "[" + m[1].str() + "]" : "[" + m[1].str() + ", " + m[2].str() + ", " + m[2].str() + "]";
        return text.substr(0, static_cast<std::size_t>(m.position(0))) + changed + text.substr(static_cast<std::size_t>(m.position(0) + m.length(0)));
      }
      case 7:  // cut short
        return text.substr(0, pick(text.size()));
      default: {  // binary bytes somewhere
        std::string bytes;
        for (std::size_t n = 1 + pick(16); n > 0; --n) bytes += static_cast<char>(pick(256));
        const std::size_t at = pick(text.size());
        return text.substr(0, at) + bytes + text.substr(at);
      }
    }
  }

 private:
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(random_); }
  std::string replaced(const std::string& text, const std::regex& token, const std::string& by) {
    std::vector<std::pair<std::size_t, std::size_t>> found;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), token); it != std::sregex_iterator(); ++it)
      found.emplace_back(static_cast<std::size_t>(it->position(0)), static_cast<std::size_t>(it->length(0)));
    if (found.empty()) return text;
    const auto [at, length] = found[pick(found.size())];
    return text.substr(0, at) + by + text.substr(at + length);
  }
  std::mt19937 random_;
};

void require_clean_outcome(const fs::path& file, const CheckResult& result, const std::string& mutant) {
  INFO("mutant:\n" << mutant.substr(0, 4000));
  INFO("stderr: " << result.err);
  REQUIRE((result.exit_code == 0 || result.exit_code == 2));
  if (result.exit_code == 2) {
    // One line, naming the file.
    CHECK(result.err.find(file.filename().string()) != std::string::npos);
    CHECK(!result.err.empty());
    CHECK(result.err.find('\n') == result.err.size() - 1);
  }
}

}  // namespace

TEST_CASE("check takes thousands of mutated scenes: accepted, or refused in one line, never a crash", "[cli][fuzz]") {
  quicksand::testing::TemporaryDirectory work("quicksand_fuzz");
  const fs::path mutant_file = work.path() / "mutant.toml", printed_file = work.path() / "printed.toml";
  std::vector<fs::path> examples;
  for (const auto& entry : fs::directory_iterator(fs::path(QUICKSAND_SOURCE_DIR) / "examples"))
    if (entry.path().extension() == ".toml") examples.push_back(entry.path());
  std::sort(examples.begin(), examples.end());
  REQUIRE(examples.size() >= 5);

  Mutator mutator(20261217);
  const int per_example = 600;
  int accepted = 0, refused = 0;
  for (const fs::path& example : examples) {
    const std::string original = read_text(example);
    for (int n = 0; n < per_example; ++n) {
      const std::string mutant = mutator.mutate(original);
      write_text(mutant_file, mutant);
      const CheckResult result = check(mutant_file);
      require_clean_outcome(mutant_file, result, mutant);
      if (result.exit_code == 2) {
        ++refused;
        continue;
      }
      ++accepted;
      // What check prints is a scene that reads back, and prints the same.
      const std::string printed = printed_scene(result.out);
      write_text(printed_file, printed);
      const CheckResult again = check(printed_file);
      INFO("accepted mutant:\n" << mutant.substr(0, 4000) << "\nprinted:\n" << printed);
      INFO("stderr: " << again.err);
      REQUIRE(again.exit_code == 0);
      CHECK(printed_scene(again.out) == printed);
    }
  }
  // Both outcomes are exercised: a campaign that only ever refused would test little.
  CAPTURE(accepted, refused);
  CHECK(accepted > 200);
  CHECK(refused > 1000);
}

TEST_CASE("check refuses keys, tables and arrays nested thousands deep in one line", "[cli][fuzz]") {
  quicksand::testing::TemporaryDirectory work("quicksand_fuzz_deep");
  const fs::path file = work.path() / "deep.toml";
  std::string dotted, header, array;
  for (int i = 0; i < 50000; ++i) dotted += "a.";
  for (int i = 0; i < 50000; ++i) header += "t.";
  for (int i = 0; i < 50000; ++i) array += "[";
  for (const std::string& text : {dotted + "b = 1\n", "[" + header + "u]\n", "x = " + array + "\n", "x = " + array + std::string(50000, ']') + "\n",
                                  std::string("y = ") + std::string(50000, '{') + "\n"}) {
    write_text(file, text);
    const CheckResult result = check(file);
    require_clean_outcome(file, result, text);
    CHECK(result.exit_code == 2);
  }
}
