#include "table_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "quicksand/nearest_name.hpp"

namespace quicksand::scene {

bool Range::contains(double value) const {
  if (!std::isfinite(value)) return false;
  if (min_open ? value <= min : value < min) return false;
  if (max_open ? value >= max : value > max) return false;
  return true;
}

std::string Range::describe() const {
  std::string text;
  const bool has_min = min > -1e300, has_max = max < 1e300;
  if (has_min && has_max)
    text = std::string("a number in ") + (min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) +
           (max_open ? ")" : "]");
  else if (has_min)
    text = std::string("a number ") + (min_open ? "> " : ">= ") + format_number(min);
  else if (has_max)
    text = std::string("a number ") + (max_open ? "< " : "<= ") + format_number(max);
  else
    text = "a finite number";
  if (!unit.empty() && unit != "-") text += " (" + std::string(unit) + ")";
  return text;
}

Range positive(std::string_view unit) { return {0.0, 1e300, true, false, unit}; }
Range non_negative(std::string_view unit) { return {0.0, 1e300, false, false, unit}; }
Range fraction_open() { return {0.0, 1.0, true, true, "-"}; }
Range fraction_closed() { return {0.0, 1.0, false, false, "-"}; }
Range any_number(std::string_view unit) { return {-1e300, 1e300, false, false, unit}; }

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

SourceLocation location(const std::string& file, const toml::source_region& region) {
  return {file, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
}

namespace {

std::string describe_node(const toml::node& value) {
  std::ostringstream out;
  if (value.is_table()) return "a table";
  if (value.is_array()) return "an array";
  value.visit([&](const auto& element) { out << element; });
  return out.str();
}

}  // namespace

TableReader::TableReader(const toml::table& table, std::string path, std::string file)
    : table_(&table), path_(std::move(path)), file_(std::move(file)) {}

std::string TableReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

SourceLocation TableReader::where() const { return location(file_, table_->source()); }

SourceLocation TableReader::where(std::string_view key) const {
  if (const toml::node* value = table_->get(key)) return location(file_, value->source());
  return where();
}

void TableReader::fail(std::string_view key, const std::string& value, const std::string& problem,
                       const std::string& allowed) const {
  throw InputError(where(key), key_path(key), value, problem, allowed);
}

const toml::node* TableReader::node(std::string_view key) {
  known_.emplace_back(key);
  return table_->get(key);
}

bool TableReader::has(std::string_view key) { return node(key) != nullptr; }

void TableReader::require_present(std::string_view key, const std::string& allowed) {
  if (node(key) != nullptr) return;
  // A missing key is most often a misspelt one: name the misspelling rather than the absence.
  for (auto&& [present, value] : *table_) {
    if (std::find(known_.begin(), known_.end(), present.str()) != known_.end()) continue;
    if (!nearest_name(present.str(), std::vector<std::string_view>{key}).empty())
      throw InputError(location(file_, present.source()), key_path(present.str()), "", "unknown key",
                       "the required key " + std::string(key) + ": " + allowed, std::string(key));
  }
  throw InputError(where(), key_path(key), "", "missing required key", allowed);
}

double TableReader::as_number(std::string_view key, const toml::node& value, const Range& range) const {
  double number = 0;
  if (const auto* integer = value.as_integer())
    number = static_cast<double>(integer->get());
  else if (const auto* floating = value.as_floating_point())
    number = floating->get();
  else
    throw InputError(location(file_, value.source()), key_path(key), describe_node(value), "not a number", range.describe());
  if (!range.contains(number))
    throw InputError(location(file_, value.source()), key_path(key), format_number(number), "out of range", range.describe());
  return number;
}

double TableReader::number(std::string_view key, const Range& range) {
  require_present(key, range.describe());
  return as_number(key, *table_->get(key), range);
}

double TableReader::number_or(std::string_view key, double fallback, const Range& range) {
  const toml::node* value = node(key);
  return value ? as_number(key, *value, range) : fallback;
}

long TableReader::integer(std::string_view key, long min, long max) {
  require_present(key, "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return integer_or(key, 0, min, max);
}

long TableReader::integer_or(std::string_view key, long fallback, long min, long max) {
  const toml::node* value = node(key);
  if (value == nullptr) return fallback;
  const std::string allowed = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const auto* integer = value->as_integer();
  if (integer == nullptr) throw InputError(location(file_, value->source()), key_path(key), describe_node(*value), "not an integer", allowed);
  if (integer->get() < min || integer->get() > max)
    throw InputError(location(file_, value->source()), key_path(key), std::to_string(integer->get()), "out of range", allowed);
  return static_cast<long>(integer->get());
}

bool TableReader::boolean(std::string_view key) {
  require_present(key, "true or false");
  return boolean_or(key, false);
}

bool TableReader::boolean_or(std::string_view key, bool fallback) {
  const toml::node* value = node(key);
  if (value == nullptr) return fallback;
  if (const auto* flag = value->as_boolean()) return flag->get();
  throw InputError(location(file_, value->source()), key_path(key), describe_node(*value), "not a boolean", "true or false");
}

std::string TableReader::text(std::string_view key) {
  require_present(key, "a string");
  return text_or(key, "");
}

std::string TableReader::text_or(std::string_view key, std::string fallback) {
  const toml::node* value = node(key);
  if (value == nullptr) return fallback;
  if (const auto* string = value->as_string()) return string->get();
  throw InputError(location(file_, value->source()), key_path(key), describe_node(*value), "not a string", "a quoted string");
}

namespace {
std::string list_words(const std::vector<std::string>& words) {
  std::string text;
  for (const auto& word : words) text += (text.empty() ? "\"" : ", \"") + word + "\"";
  return text;
}
}  // namespace

std::string TableReader::choice(std::string_view key, const std::vector<std::string>& allowed) {
  require_present(key, "one of " + list_words(allowed));
  return choice_or(key, "", allowed);
}

std::string TableReader::choice_or(std::string_view key, std::string fallback, const std::vector<std::string>& allowed) {
  const toml::node* value = node(key);
  if (value == nullptr) return fallback;
  const auto* string = value->as_string();
  if (string == nullptr)
    throw InputError(location(file_, value->source()), key_path(key), describe_node(*value), "not a string", "one of " + list_words(allowed));
  if (std::find(allowed.begin(), allowed.end(), string->get()) == allowed.end())
    throw InputError(location(file_, value->source()), key_path(key), "\"" + string->get() + "\"", "unknown choice",
                     "one of " + list_words(allowed), nearest_name(string->get(), allowed));
  return string->get();
}

std::optional<std::vector<double>> TableReader::numbers_if(std::string_view key, std::size_t count, const Range& range) {
  const toml::node* value = node(key);
  if (value == nullptr) return std::nullopt;
  const std::string allowed = (count == 0 ? std::string("an array of one or more numbers, each ")
                                          : "an array of " + std::to_string(count) + " numbers, each ") + range.describe();
  const auto* array = value->as_array();
  if (array == nullptr) throw InputError(location(file_, value->source()), key_path(key), describe_node(*value), "not an array", allowed);
  if ((count > 0 && array->size() != count) || array->empty())
    throw InputError(location(file_, value->source()), key_path(key), std::to_string(array->size()) + " values",
                     "wrong number of values", allowed);
  std::vector<double> result;
  for (std::size_t i = 0; i < array->size(); ++i)
    result.push_back(as_number(std::string(key) + "[" + std::to_string(i) + "]", *array->get(i), range));
  return result;
}

std::vector<double> TableReader::numbers(std::string_view key, std::size_t count, const Range& range) {
  require_present(key, count == 0 ? "an array of numbers" : "an array of " + std::to_string(count) + " numbers");
  return *numbers_if(key, count, range);
}

std::vector<std::string> TableReader::texts_or(std::string_view key, std::vector<std::string> fallback,
                                               const std::vector<std::string>& allowed) {
  const toml::node* value = node(key);
  if (value == nullptr) return fallback;
  const auto* array = value->as_array();
  if (array == nullptr)
    throw InputError(location(file_, value->source()), key_path(key), describe_node(*value), "not an array", "an array of " + list_words(allowed));
  std::vector<std::string> result;
  for (const auto& element : *array) {
    const auto* string = element.as_string();
    if (string == nullptr)
      throw InputError(location(file_, element.source()), key_path(key), describe_node(element), "not a string", "one of " + list_words(allowed));
    if (std::find(allowed.begin(), allowed.end(), string->get()) == allowed.end())
      throw InputError(location(file_, element.source()), key_path(key), "\"" + string->get() + "\"", "unknown name",
                       "one of " + list_words(allowed), nearest_name(string->get(), allowed));
    result.push_back(string->get());
  }
  return result;
}

std::optional<TableReader> TableReader::table_if(std::string_view key) {
  const toml::node* value = node(key);
  if (value == nullptr) return std::nullopt;
  if (const auto* table = value->as_table()) return TableReader(*table, key_path(key), file_);
  throw InputError(location(file_, value->source()), key_path(key), describe_node(*value), "not a table", "a [" + key_path(key) + "] table");
}

TableReader TableReader::table(std::string_view key) {
  require_present(key, "a [" + key_path(key) + "] table");
  return *table_if(key);
}

std::vector<TableReader> TableReader::tables(std::string_view key) {
  const toml::node* value = node(key);
  std::vector<TableReader> result;
  if (value == nullptr) return result;
  const auto* array = value->as_array();
  if (array == nullptr || !array->is_array_of_tables())
    throw InputError(location(file_, value->source()), key_path(key), describe_node(*value), "not an array of tables",
                     "[[" + key_path(key) + "]] entries");
  for (std::size_t i = 0; i < array->size(); ++i)
    result.emplace_back(*array->get(i)->as_table(), key_path(key) + "[" + std::to_string(i) + "]", file_);
  return result;
}

void TableReader::finish() const {
  for (auto&& [key, value] : *table_) {
    if (std::find(known_.begin(), known_.end(), key.str()) != known_.end()) continue;
    std::vector<std::string> valid(known_.begin(), known_.end());
    std::sort(valid.begin(), valid.end());
    valid.erase(std::unique(valid.begin(), valid.end()), valid.end());
    std::string allowed;
    for (const auto& name : valid) allowed += (allowed.empty() ? "" : ", ") + name;
    throw InputError(location(file_, key.source()), key_path(key.str()), "", "unknown key",
                     allowed.empty() ? std::string("no keys here") : allowed, nearest_name(key.str(), valid));
  }
}

}  // namespace quicksand::scene
