#include "quicksand/io/csv_writer.hpp"

#include "quicksand/errors.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace quicksand::io {
namespace {

// Shortest text that reads back as the same double.
void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void require_csv_text(const std::filesystem::path& path, const std::string& what, const std::string& text) {
  if (text.find_first_of(",\"\r\n") != std::string::npos)
    throw std::invalid_argument(path.string() + ": column " + what + " \"" + text +
                                "\" may not hold ',', '\"' or a line break");
}

std::vector<CsvColumn> checked_columns(const std::filesystem::path& path, std::vector<CsvColumn> columns) {
  if (columns.empty()) throw std::invalid_argument(path.string() + ": a CSV file needs at least one column");
  for (const CsvColumn& column : columns) {
    if (column.name.empty()) throw std::invalid_argument(path.string() + ": a column has no name");
    require_csv_text(path, "name", column.name);
    require_csv_text(path, "unit", column.unit);
  }
  return columns;
}

std::string column_list(const std::vector<CsvColumn>& columns) {
  std::string list = csv_header(columns);
  for (char& c : list)
    if (c == ',') c = ' ';
  return list;
}

// The folder of a CSV file, made when missing.
void make_parent(const std::filesystem::path& path) {
  if (!path.has_parent_path()) return;
  std::error_code error;
  std::filesystem::create_directories(path.parent_path(), error);
  if (error) throw OutputError("cannot make the folder " + path.parent_path().string() + ": " + error.message());
}

[[noreturn]] void fail_io(const std::filesystem::path& path, const std::string& action) {
  throw OutputError("cannot " + action + " " + path.string() + ": " + std::strerror(errno));
}

// The rows of an earlier run worth keeping: complete (ended by a line break and with one field per
// column; a run killed mid-write may leave a partial last line) and not later than `time`.
std::string kept_rows(const std::filesystem::path& path, const std::string& header, std::size_t column_count,
                      double time) {
  std::ifstream file(path, std::ios::binary);
  if (!file) fail_io(path, "read");
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string text = buffer.str();
  if (text.empty()) return {};  // killed before its header was written

  const std::size_t header_end = text.find('\n');
  const std::string found = text.substr(0, header_end);
  if (found != header)
    throw std::runtime_error(path.string() + ": its header \"" + found + "\" is not this run's \"" + header +
                             "\", so its rows cannot be continued");
  std::string kept;
  if (header_end == std::string::npos) return kept;
  for (std::size_t start = header_end + 1; start < text.size();) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) break;
    const std::string_view line(text.data() + start, end - start);
    start = end + 1;
    if (static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1 != column_count) continue;
    double first = 0.0;
    const char* line_end = line.data() + line.size();
    const auto parsed = std::from_chars(line.data(), line_end, first);
    if (parsed.ec != std::errc() || (parsed.ptr != line_end && *parsed.ptr != ',') || !(first <= time)) continue;
    kept.append(line).push_back('\n');
  }
  return kept;
}

}  // namespace

std::string csv_header(const std::vector<CsvColumn>& columns) {
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) header += ',';
    header += columns[i].name;
    if (!columns[i].unit.empty()) header += " [" + columns[i].unit + "]";
  }
  return header;
}

CsvWriter::CsvWriter(std::filesystem::path path, std::vector<CsvColumn> columns)
    : path_(std::move(path)), columns_(checked_columns(path_, std::move(columns))) {
  make_parent(path_);
  file_.reset(std::fopen(path_.c_str(), "wb"));
  if (!file_) fail_io(path_, "create");
  std::setvbuf(file_.get(), nullptr, _IONBF, 0);
  put(csv_header(columns_) + "\n");
}

CsvWriter::CsvWriter(std::filesystem::path path, std::vector<CsvColumn> columns, CsvRestart restart)
    : path_(std::move(path)), columns_(checked_columns(path_, std::move(columns))) {
  make_parent(path_);
  const std::string header = csv_header(columns_);
  std::string text = header + "\n";
  if (std::filesystem::exists(path_)) text += kept_rows(path_, header, columns_.size(), restart.time);

  // Replace the file whole, so that a failure here leaves the earlier run's file as it was.
  std::filesystem::path temporary = path_;
  temporary += ".part";
  {
    std::unique_ptr<std::FILE, Close> rewritten(std::fopen(temporary.c_str(), "wb"));
    if (!rewritten) fail_io(temporary, "create");
    if (std::fwrite(text.data(), 1, text.size(), rewritten.get()) != text.size() ||
        std::fflush(rewritten.get()) != 0) {
      const int error = errno;
      rewritten.reset();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      errno = error;
      fail_io(temporary, "write");
    }
  }
  std::error_code renamed;
  std::filesystem::rename(temporary, path_, renamed);
  if (renamed) throw OutputError("cannot rename " + temporary.string() + " to " + path_.filename().string() + ": " + renamed.message());
  file_.reset(std::fopen(path_.c_str(), "ab"));
  if (!file_) fail_io(path_, "open");
  std::setvbuf(file_.get(), nullptr, _IONBF, 0);
}

void CsvWriter::write_row(std::span<const double> values) {
  if (values.size() != columns_.size())
    throw std::invalid_argument(path_.string() + ": a row needs " + std::to_string(columns_.size()) + " values (" +
                                column_list(columns_) + "), " + std::to_string(values.size()) + " given");
  write_rows(values);
}

void CsvWriter::write_rows(std::span<const double> values) {
  const std::size_t width = columns_.size();
  if (values.size() % width != 0)
    throw std::invalid_argument(path_.string() + ": " + std::to_string(values.size()) +
                                " values do not make whole rows of " + std::to_string(width) + " (" +
                                column_list(columns_) + ")");
  line_.clear();
  for (std::size_t i = 0; i < values.size(); ++i) {
    append_number(line_, values[i]);
    line_ += (i + 1) % width == 0 ? '\n' : ',';
  }
  put(line_);
}

void CsvWriter::put(const std::string& text) {
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), file_.get()) != text.size() || std::fflush(file_.get()) != 0)
    fail_io(path_, "write to");
}

MonitorWriter::MonitorWriter(std::filesystem::path path, std::vector<CsvColumn> quantities,
                             std::optional<CsvRestart> restart)
    : csv_([&] {
        quantities.insert(quantities.begin(), CsvColumn{"time", "s"});
        return restart ? CsvWriter(std::move(path), std::move(quantities), *restart)
                       : CsvWriter(std::move(path), std::move(quantities));
      }()),
      row_(csv_.columns().size()) {}

void MonitorWriter::write(double time, std::span<const double> values) {
  if (values.size() + 1 != row_.size())
    throw std::invalid_argument(path().string() + ": " + std::to_string(values.size()) + " values given, expected " +
                                std::to_string(row_.size() - 1) + ", one per quantity (" +
                                column_list({csv_.columns().begin() + 1, csv_.columns().end()}) + ")");
  row_[0] = time;
  std::copy(values.begin(), values.end(), row_.begin() + 1);
  csv_.write_row(row_);
}

namespace {

std::vector<CsvColumn> probe_columns(CsvColumn quantity) {
  return {{"time", "s"}, {"arc_length", "m"}, {"x", "m"}, {"y", "m"}, {"z", "m"}, std::move(quantity)};
}

CsvWriter probe_csv(std::filesystem::path path, CsvColumn quantity, const std::optional<CsvRestart>& restart,
                    std::size_t point_count) {
  if (point_count == 0) throw std::invalid_argument(path.string() + ": a line probe needs at least one point");
  if (restart) return {std::move(path), probe_columns(std::move(quantity)), *restart};
  return {std::move(path), probe_columns(std::move(quantity))};
}

constexpr std::size_t probe_width = 6;

}  // namespace

LineProbeWriter::LineProbeWriter(std::filesystem::path path, CsvColumn quantity,
                                 std::vector<std::array<double, 3>> points, std::optional<CsvRestart> restart)
    : csv_(probe_csv(std::move(path), std::move(quantity), restart, points.size())), point_count_(points.size()) {
  block_.assign(probe_width * points.size(), 0.0);
  double arc_length = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (p > 0)
      arc_length += std::hypot(points[p][0] - points[p - 1][0], points[p][1] - points[p - 1][1],
                               points[p][2] - points[p - 1][2]);
    double* row = block_.data() + probe_width * p;
    row[1] = arc_length;
    row[2] = points[p][0];
    row[3] = points[p][1];
    row[4] = points[p][2];
  }
}

void LineProbeWriter::write(double time, std::span<const double> values) {
  if (values.size() != point_count_)
    throw std::invalid_argument(path().string() + ": " + std::to_string(values.size()) + " values given, expected " +
                                std::to_string(point_count_) + ", one per probe point");
  for (std::size_t p = 0; p < point_count_; ++p) {
    block_[probe_width * p] = time;
    block_[probe_width * p + 5] = values[p];
  }
  csv_.write_rows(block_);
}

}  // namespace quicksand::io
