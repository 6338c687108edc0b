#pragma once
// quicksand's CSV files as a test reads them: a header of "name [unit]" cells, then rows of numbers.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace quicksand::testing {

// The rows of a CSV file after its header, as numbers.
inline std::vector<std::vector<double>> csv_rows(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// The index of the column called `name` (its header's "name [unit]"); fails the test without one.
inline std::size_t csv_column_index(const std::filesystem::path& file, const std::string& name) {
  std::ifstream in(file);
  std::string header;
  std::getline(in, header);
  std::stringstream cells(header);
  std::string cell;
  std::size_t index = 0, found = std::string::npos;
  for (; std::getline(cells, cell, ','); ++index)
    if (cell.rfind(name + " [", 0) == 0) found = index;
  INFO(file.string() << ": column " << name);
  REQUIRE(found != std::string::npos);
  return found;
}

// The named column of a CSV file.
inline std::vector<double> csv_column(const std::filesystem::path& file, const std::string& name) {
  const std::size_t index = csv_column_index(file, name);
  std::vector<double> values;
  for (const auto& row : csv_rows(file)) values.push_back(row.at(index));
  return values;
}

}  // namespace quicksand::testing
