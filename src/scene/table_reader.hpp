#pragma once
// Strict reading of one TOML table: every key asked for is recorded, and finish() turns any key
// nobody asked for into an InputError with the nearest valid key. Every error points into the file.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "quicksand/errors.hpp"

namespace quicksand::scene {

// An allowed closed or open interval for a number, with its unit for the message.
struct Range {
  double min = -1e300;
  double max = 1e300;
  bool min_open = false;
  bool max_open = false;
  std::string_view unit = "";
  bool contains(double value) const;
  std::string describe() const;
};
Range positive(std::string_view unit);
Range non_negative(std::string_view unit);
Range fraction_open();    // (0, 1)
Range fraction_closed();  // [0, 1]
Range any_number(std::string_view unit);

std::string format_number(double value);
SourceLocation location(const std::string& file, const toml::source_region& region);

class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, std::string file);

  // Required and defaulted scalars.
  double number(std::string_view key, const Range& range);
  double number_or(std::string_view key, double fallback, const Range& range);
  long integer(std::string_view key, long min, long max);
  long integer_or(std::string_view key, long fallback, long min, long max);
  bool boolean(std::string_view key);
  bool boolean_or(std::string_view key, bool fallback);
  std::string text(std::string_view key);
  std::string text_or(std::string_view key, std::string fallback);
  // One of a fixed set of words.
  std::string choice(std::string_view key, const std::vector<std::string>& allowed);
  std::string choice_or(std::string_view key, std::string fallback, const std::vector<std::string>& allowed);
  // Arrays: `count` values (0: any number, at least one).
  std::vector<double> numbers(std::string_view key, std::size_t count, const Range& range);
  std::optional<std::vector<double>> numbers_if(std::string_view key, std::size_t count, const Range& range);
  std::vector<std::string> texts_or(std::string_view key, std::vector<std::string> fallback,
                                    const std::vector<std::string>& allowed);

  bool has(std::string_view key);  // marks the key as known
  std::optional<TableReader> table_if(std::string_view key);
  TableReader table(std::string_view key);
  std::vector<TableReader> tables(std::string_view key);  // an array of tables; absent: none

  // Throws for the first key in the table that no call above asked for.
  void finish() const;

  std::string key_path(std::string_view key) const;  // "solids[0].density"
  SourceLocation where(std::string_view key) const;  // the key's value, or the table when absent
  SourceLocation where() const;                      // the table itself
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(std::string_view key, const std::string& value, const std::string& problem,
                         const std::string& allowed) const;
  const toml::node* node(std::string_view key);

 private:
  const toml::table* table_;
  std::string path_;
  std::string file_;
  mutable std::vector<std::string> known_;
  void require_present(std::string_view key, const std::string& allowed);
  double as_number(std::string_view key, const toml::node& value, const Range& range) const;
};

}  // namespace quicksand::scene
