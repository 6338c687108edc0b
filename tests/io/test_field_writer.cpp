// Field and particle output, read back through the HDF5 C API directly (not through the writer's
// own reader), so that a mistake shared by writer and reader cannot hide.
#include <hdf5.h>

#include <catch2/catch.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "quicksand/io/field_writer.hpp"

#include "../support/temporary_directory.hpp"

namespace fs = std::filesystem;
using namespace quicksand::io;

namespace {

// Each test writes into its own directory.
struct TemporaryDirectory : quicksand::testing::TemporaryDirectory {
  TemporaryDirectory() : quicksand::testing::TemporaryDirectory("quicksand_io") {}
};

// --- raw HDF5 reading -------------------------------------------------------------------------

struct RawDataset {
  std::vector<hsize_t> dims;
  std::vector<double> values;
};

RawDataset raw_dataset(const fs::path& file, const std::string& name) {
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(h5 >= 0);
  const hid_t dataset = H5Dopen2(h5, name.c_str(), H5P_DEFAULT);
  REQUIRE(dataset >= 0);
  const hid_t space = H5Dget_space(dataset);
  RawDataset raw;
  raw.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, raw.dims.data(), nullptr);
  raw.values.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!raw.values.empty())
    CHECK(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.values.data()) >= 0);
  H5Sclose(space);
  H5Dclose(dataset);
  H5Fclose(h5);
  return raw;
}

bool raw_exists(const fs::path& file, const std::string& name) {
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (h5 < 0) return false;
  const htri_t exists = H5Lexists(h5, name.c_str(), H5P_DEFAULT);
  H5Fclose(h5);
  return exists > 0;
}

// An attribute of `object` ("/" for the file), read as a string, a double or an int64.
template <class Read>
void with_attribute(const fs::path& file, const std::string& object, const std::string& name, Read read) {
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(h5 >= 0);
  const hid_t owner = H5Oopen(h5, object.c_str(), H5P_DEFAULT);
  REQUIRE(owner >= 0);
  const hid_t attribute = H5Aopen(owner, name.c_str(), H5P_DEFAULT);
  REQUIRE(attribute >= 0);
  read(attribute);
  H5Aclose(attribute);
  H5Oclose(owner);
  H5Fclose(h5);
}

std::string raw_string_attribute(const fs::path& file, const std::string& object, const std::string& name) {
  std::string value;
  with_attribute(file, object, name, [&](hid_t attribute) {
    const hid_t type = H5Aget_type(attribute);
    REQUIRE(H5Tget_class(type) == H5T_STRING);
    std::string buffer(H5Tget_size(type), '\0');
    CHECK(H5Aread(attribute, type, buffer.data()) >= 0);
    value = buffer.substr(0, buffer.find('\0'));
    H5Tclose(type);
  });
  return value;
}

double raw_double_attribute(const fs::path& file, const std::string& name) {
  double value = 0.0;
  with_attribute(file, "/", name,
                 [&](hid_t attribute) { CHECK(H5Aread(attribute, H5T_NATIVE_DOUBLE, &value) >= 0); });
  return value;
}

std::int64_t raw_integer_attribute(const fs::path& file, const std::string& name) {
  std::int64_t value = 0;
  with_attribute(file, "/", name,
                 [&](hid_t attribute) { CHECK(H5Aread(attribute, H5T_NATIVE_INT64, &value) >= 0); });
  return value;
}

// --- XDMF text --------------------------------------------------------------------------------

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  REQUIRE(file);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::string attribute_of(const std::string& element, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t start = element.find(key);
  if (start == std::string::npos) return "";
  const std::size_t value = start + key.size();
  return element.substr(value, element.find('"', value) - value);
}

// Every opening tag <Tag ...> in document order.
std::vector<std::string> elements(const std::string& xml, const std::string& tag) {
  std::vector<std::string> found;
  for (std::size_t at = xml.find("<" + tag + " "); at != std::string::npos; at = xml.find("<" + tag + " ", at + 1))
    found.push_back(xml.substr(at, xml.find('>', at) - at + 1));
  return found;
}

std::vector<std::size_t> numbers(const std::string& text) {
  std::vector<std::size_t> values;
  std::istringstream stream(text);
  for (std::size_t value; stream >> value;) values.push_back(value);
  return values;
}

double parse_double(const std::string& text) {
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  REQUIRE(result.ec == std::errc());
  REQUIRE(result.ptr == text.data() + text.size());
  return value;
}

struct DataItem {
  std::vector<std::size_t> dimensions;
  std::string file;
  std::string dataset;
};

std::vector<DataItem> data_items(const std::string& xml) {
  std::vector<DataItem> items;
  for (std::size_t at = xml.find("<DataItem "); at != std::string::npos; at = xml.find("<DataItem ", at + 1)) {
    const std::size_t close = xml.find('>', at);
    const std::string opening = xml.substr(at, close - at + 1);
    CHECK(attribute_of(opening, "Format") == "HDF");
    const std::string text_start = xml.substr(close + 1, 200);
    CHECK(attribute_of(opening, "NumberType") ==
          (text_start.find("/particles/vertex<") != std::string::npos ? "Int" : "Float"));
    CHECK(attribute_of(opening, "Precision") == "8");
    const std::string text = xml.substr(close + 1, xml.find("</DataItem>", close) - close - 1);
    const std::size_t colon = text.find(':');
    REQUIRE(colon != std::string::npos);
    items.push_back({numbers(attribute_of(opening, "Dimensions")), text.substr(0, colon), text.substr(colon + 1)});
  }
  return items;
}

// Every DataItem of the .xmf names a dataset that exists, in a file beside the .xmf, with
// exactly the shape the DataItem declares.
void check_data_items_match_files(const fs::path& xmf) {
  const std::vector<DataItem> items = data_items(read_text(xmf));
  CHECK(!items.empty());
  for (const DataItem& item : items) {
    INFO(item.file << ":" << item.dataset);
    const fs::path file = xmf.parent_path() / item.file;
    REQUIRE(fs::exists(file));
    REQUIRE(raw_exists(file, item.dataset));
    const RawDataset raw = raw_dataset(file, item.dataset);
    CHECK(std::vector<std::size_t>(raw.dims.begin(), raw.dims.end()) == item.dimensions);
  }
}

std::vector<double> xmf_times(const fs::path& xmf) {
  std::vector<double> times;
  for (const std::string& time : elements(read_text(xmf), "Time")) times.push_back(parse_double(attribute_of(time, "Value")));
  return times;
}

// --- grids and fields -------------------------------------------------------------------------

// Geometric grading: each cell `ratio` times the previous.
std::vector<double> graded_nodes(double start, double first_width, double ratio, std::size_t cells) {
  std::vector<double> nodes{start};
  double width = first_width;
  for (std::size_t i = 0; i < cells; ++i, width *= ratio) nodes.push_back(nodes.back() + width);
  return nodes;
}

// Values with full mantissas, distinct everywhere, so that any reordering or rounding shows.
std::vector<double> distinct_values(std::size_t count, double seed) {
  std::vector<double> values(count);
  for (std::size_t n = 0; n < count; ++n) values[n] = seed + std::sin(0.7 * static_cast<double>(n) + seed) / 3.0;
  return values;
}

bool no_part_files(const fs::path& directory) {
  for (const auto& entry : fs::directory_iterator(directory))
    if (entry.path().extension() == ".part") return false;
  return true;
}

}  // namespace

TEST_CASE("grid shapes follow the storage order, slowest axis first", "[io][field]") {
  const RectilinearGrid grid{graded_nodes(0, 1, 1.1, 3), graded_nodes(0, 1, 1.2, 4), graded_nodes(0, 1, 0.9, 5)};
  CHECK(grid.dimension() == 3);
  CHECK(grid.cell_shape() == std::vector<std::size_t>{5, 4, 3});
  CHECK(grid.face_shape(Axis::x) == std::vector<std::size_t>{5, 4, 4});
  CHECK(grid.face_shape(Axis::y) == std::vector<std::size_t>{5, 5, 3});
  CHECK(grid.face_shape(Axis::z) == std::vector<std::size_t>{6, 4, 3});
  CHECK(grid.node_shape() == std::vector<std::size_t>{6, 5, 4});
  CHECK(grid.cell_count() == 60);
  CHECK(grid.face_count(Axis::x) == 80);

  const RectilinearGrid flat{graded_nodes(0, 1, 1.1, 3), graded_nodes(0, 1, 1.2, 4), {}};
  CHECK(flat.dimension() == 2);
  CHECK(flat.cell_shape() == std::vector<std::size_t>{4, 3});
  CHECK(flat.face_shape(Axis::x) == std::vector<std::size_t>{4, 4});
  CHECK(flat.face_shape(Axis::y) == std::vector<std::size_t>{5, 3});
  CHECK(flat.node_shape() == std::vector<std::size_t>{5, 4});
  CHECK_THROWS_AS(flat.face_shape(Axis::z), std::invalid_argument);

  CHECK_THROWS_WITH(validate(RectilinearGrid{{0.0, 1.0, 1.0}, {0.0, 1.0}, {}}), Catch::Contains("increase strictly"));
  CHECK_THROWS_WITH(validate(RectilinearGrid{{0.0}, {0.0, 1.0}, {}}), Catch::Contains("x_nodes"));
  CHECK_THROWS_WITH(validate(RectilinearGrid{{0.0, 1.0}, {0.0, 1.0}, {2.0}}), Catch::Contains("z_nodes"));
}

TEST_CASE("2D graded grid: fields, grid and attributes read back bit-exact", "[io][field]") {
  TemporaryDirectory directory;
  const RectilinearGrid grid{graded_nodes(-0.05, 0.01, 1.3, 4), graded_nodes(0.0, 0.002, 0.8, 3), {}};
  const std::size_t nx = 4, ny = 3;
  const std::vector<double> eps_f = distinct_values(nx * ny, 0.4);
  const std::vector<double> u_f = distinct_values((nx + 1) * ny, -0.1);
  const std::vector<double> v_f = distinct_values(nx * (ny + 1), 0.2);

  FieldWriter writer(directory.path(), "bed", grid);
  const fs::path file = writer.begin(0.125, 12)
                            .add_cell_field("eps_f", "1", eps_f)
                            .add_face_field(Axis::x, "u_f", "m/s", u_f)
                            .add_face_field(Axis::y, "v_f", "m/s", v_f)
                            .finish();
  CHECK(file == directory.path() / "bed_000012.h5");
  REQUIRE(fs::exists(file));
  CHECK(no_part_files(directory.path()));

  CHECK(raw_double_attribute(file, "time") == 0.125);
  CHECK(raw_integer_attribute(file, "step") == 12);
  CHECK(raw_integer_attribute(file, "dimension") == 2);
  CHECK(raw_string_attribute(file, "/", "time_units") == "s");
  CHECK(raw_string_attribute(file, "/", "program") == "quicksand");
  CHECK(raw_string_attribute(file, "/", "version") == QUICKSAND_VERSION);

  const RawDataset x = raw_dataset(file, "/grid/x_nodes");
  CHECK(x.values == grid.x_nodes);
  CHECK(raw_dataset(file, "/grid/y_nodes").values == grid.y_nodes);
  CHECK_FALSE(raw_exists(file, "/grid/z_nodes"));
  CHECK(raw_string_attribute(file, "/grid/x_nodes", "units") == "m");

  const RawDataset cells = raw_dataset(file, "/fields/eps_f");
  CHECK(cells.dims == std::vector<hsize_t>{ny, nx});
  CHECK(cells.values == eps_f);  // bit-exact: == on doubles
  CHECK(raw_string_attribute(file, "/fields/eps_f", "units") == "1");
  CHECK(raw_string_attribute(file, "/fields/eps_f", "centring") == "cell");

  const RawDataset x_faces = raw_dataset(file, "/fields/u_f_xface");
  CHECK(x_faces.dims == std::vector<hsize_t>{ny, nx + 1});
  CHECK(x_faces.values == u_f);
  CHECK(raw_string_attribute(file, "/fields/u_f_xface", "centring") == "x-face");
  CHECK(raw_string_attribute(file, "/fields/u_f_xface", "units") == "m/s");

  const RawDataset y_faces = raw_dataset(file, "/fields/v_f_yface");
  CHECK(y_faces.dims == std::vector<hsize_t>{ny + 1, nx});
  CHECK(y_faces.values == v_f);
  CHECK(raw_string_attribute(file, "/fields/v_f_yface", "centring") == "y-face");

  // The cell copies: the mean of the two faces bounding each cell, x fastest.
  const RawDataset u_cells = raw_dataset(file, "/fields/u_f");
  const RawDataset v_cells = raw_dataset(file, "/fields/v_f");
  CHECK(u_cells.dims == std::vector<hsize_t>{ny, nx});
  CHECK(raw_string_attribute(file, "/fields/u_f", "centring") == "cell");
  CHECK(raw_string_attribute(file, "/fields/u_f", "interpolated_from") == "u_f_xface");
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      CHECK(u_cells.values[i + nx * j] == 0.5 * (u_f[i + (nx + 1) * j] + u_f[i + 1 + (nx + 1) * j]));
      CHECK(v_cells.values[i + nx * j] == 0.5 * (v_f[i + nx * j] + v_f[i + nx * (j + 1)]));
    }
}

TEST_CASE("3D graded grid: x varies fastest and every shape is (nz, ny, nx)-ordered", "[io][field]") {
  TemporaryDirectory directory;
  // Three different cell counts, so that a transposed shape or index cannot pass.
  const RectilinearGrid grid{graded_nodes(0.0, 0.1, 1.5, 3), graded_nodes(0.0, 0.05, 1.1, 4),
                             graded_nodes(-1.0, 0.2, 0.7, 5)};
  const std::size_t nx = 3, ny = 4, nz = 5;
  std::vector<double> code(nx * ny * nz);  // cell (i, j, k) holds i + 10 j + 100 k
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) code[i + nx * (j + ny * k)] = static_cast<double>(i + 10 * j + 100 * k);
  const std::vector<double> w_f = distinct_values(nx * ny * (nz + 1), 0.01);
  const std::vector<double> p = distinct_values(nx * ny * nz, 1.0e5);

  FieldWriter writer(directory.path(), "column", grid);
  const fs::path file = writer.begin(2.5e-3, 7)
                            .add_cell_field("code", "1", code)
                            .add_cell_field("p", "Pa", p)
                            .add_face_field(Axis::z, "w_f", "m/s", w_f)
                            .finish();

  CHECK(raw_integer_attribute(file, "dimension") == 3);
  CHECK(raw_dataset(file, "/grid/z_nodes").values == grid.z_nodes);
  const RawDataset stored = raw_dataset(file, "/fields/code");
  REQUIRE(stored.dims == std::vector<hsize_t>{nz, ny, nx});
  CHECK(stored.values == code);
  // The C-order position [k][j][i] of the (nz, ny, nx) dataset is cell (i, j, k).
  CHECK(stored.values[(4 * ny + 3) * nx + 2] == 2 + 10 * 3 + 100 * 4);
  CHECK(raw_dataset(file, "/fields/p").values == p);
  CHECK(raw_string_attribute(file, "/fields/p", "units") == "Pa");

  const RawDataset z_faces = raw_dataset(file, "/fields/w_f_zface");
  CHECK(z_faces.dims == std::vector<hsize_t>{nz + 1, ny, nx});
  CHECK(z_faces.values == w_f);
  CHECK(raw_string_attribute(file, "/fields/w_f_zface", "centring") == "z-face");
  const RawDataset w_cells = raw_dataset(file, "/fields/w_f");
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t below = i + nx * (j + ny * k);
        CHECK(w_cells.values[below] == 0.5 * (w_f[below] + w_f[below + nx * ny]));
      }

  // The writer's own reader sees the same.
  const StoredField back = read_field(file, "w_f_zface");
  CHECK(back.values == w_f);
  CHECK(back.shape == std::vector<std::size_t>{nz + 1, ny, nx});
  CHECK(back.units == "m/s");
  CHECK(back.centring == "z-face");
  const RectilinearGrid grid_back = read_grid(file);
  CHECK(grid_back.x_nodes == grid.x_nodes);
  CHECK(grid_back.y_nodes == grid.y_nodes);
  CHECK(grid_back.z_nodes == grid.z_nodes);
  CHECK(read_attribute_double(file, "time") == 2.5e-3);
  CHECK(read_attribute_integer(file, "step") == 7);
  CHECK(read_attribute_string(file, "program") == "quicksand");
}

TEST_CASE("the XDMF lists every output so far, and its DataItems match the .h5 arrays", "[io][field][xdmf]") {
  TemporaryDirectory directory;
  const bool three_d = GENERATE(false, true);
  const RectilinearGrid grid{graded_nodes(0.0, 0.1, 1.2, 3), graded_nodes(0.0, 0.1, 0.9, 4),
                             three_d ? graded_nodes(0.0, 0.1, 1.1, 2) : std::vector<double>{}};
  const std::vector<double> cells = distinct_values(grid.cell_count(), 1.0);
  const std::vector<double> faces = distinct_values(grid.face_count(Axis::y), 2.0);
  // Times that need all 17 digits, and one that is not a multiple of anything.
  const std::vector<double> times{0.0, 0.1, 1.0 / 3.0, 2.718281828459045};

  FieldWriter writer(directory.path(), "run", grid);
  for (std::size_t n = 0; n < times.size(); ++n) {
    writer.begin(times[n], static_cast<long>(100 * n))
        .add_cell_field("eps_f", "1", cells)
        .add_face_field(Axis::y, "v_f", "m/s", faces)
        .finish();
    // After each output the .xmf on disk already lists it: a run killed now keeps it.
    const std::vector<double> listed = xmf_times(writer.xdmf_path());
    CHECK(listed == std::vector<double>(times.begin(), times.begin() + static_cast<long>(n) + 1));
  }
  CHECK(writer.output_count() == times.size());
  CHECK(writer.xdmf_path() == directory.path() / "run.xmf");
  CHECK(no_part_files(directory.path()));

  const std::string xml = read_text(writer.xdmf_path());
  const std::vector<std::string> collections = elements(xml, "Grid");
  REQUIRE(collections.size() == 1 + times.size());
  CHECK(attribute_of(collections[0], "GridType") == "Collection");
  CHECK(attribute_of(collections[0], "CollectionType") == "Temporal");

  const std::vector<std::string> topologies = elements(xml, "Topology");
  REQUIRE(topologies.size() == times.size());
  for (const std::string& topology : topologies) {
    CHECK(attribute_of(topology, "TopologyType") == (three_d ? "3DRectMesh" : "2DRectMesh"));
    CHECK(numbers(attribute_of(topology, "Dimensions")) == grid.node_shape());
  }
  for (const std::string& geometry : elements(xml, "Geometry"))
    CHECK(attribute_of(geometry, "GeometryType") == (three_d ? "VXVYVZ" : "VXVY"));

  // Cell attributes only: eps_f and the cell copy v_f, never the raw v_f_yface.
  const std::vector<std::string> attributes = elements(xml, "Attribute");
  REQUIRE(attributes.size() == 2 * times.size());
  for (const std::string& attribute : attributes) {
    CHECK(attribute_of(attribute, "Center") == "Cell");
    CHECK(attribute_of(attribute, "AttributeType") == "Scalar");
    CHECK((attribute_of(attribute, "Name") == "eps_f" || attribute_of(attribute, "Name") == "v_f"));
  }
  CHECK(xml.find("v_f_yface") == std::string::npos);

  // Per grid: VX, VY(, VZ) as long as the node arrays, then the cell fields shaped as the cells.
  const std::vector<DataItem> items = data_items(xml);
  const std::size_t per_grid = static_cast<std::size_t>(grid.dimension()) + 2;
  REQUIRE(items.size() == per_grid * times.size());
  for (std::size_t n = 0; n < times.size(); ++n) {
    const DataItem* item = &items[per_grid * n];
    CHECK(item[0].file == writer.file_path(static_cast<long>(100 * n)).filename().string());
    CHECK(item[0].dataset == "/grid/x_nodes");
    CHECK(item[0].dimensions == std::vector<std::size_t>{grid.x_nodes.size()});
    CHECK(item[1].dataset == "/grid/y_nodes");
    CHECK(item[1].dimensions == std::vector<std::size_t>{grid.y_nodes.size()});
    if (three_d) CHECK(item[2].dimensions == std::vector<std::size_t>{grid.z_nodes.size()});
    CHECK(item[per_grid - 2].dimensions == grid.cell_shape());
    CHECK(item[per_grid - 1].dimensions == grid.cell_shape());
  }
  check_data_items_match_files(writer.xdmf_path());
}

TEST_CASE("writing a step again replaces its file and its entry", "[io][field][xdmf]") {
  TemporaryDirectory directory;
  const RectilinearGrid grid{{0.0, 1.0, 3.0}, {0.0, 0.5}, {}};
  FieldWriter writer(directory.path(), "bed", grid);
  writer.begin(1.0, 10).add_cell_field("p", "Pa", std::vector<double>{1.0, 2.0}).finish();
  writer.begin(2.0, 20).add_cell_field("p", "Pa", std::vector<double>{3.0, 4.0}).finish();
  writer.begin(1.5, 10).add_cell_field("p", "Pa", std::vector<double>{5.0, 6.0}).finish();
  CHECK(writer.output_count() == 2);
  CHECK(xmf_times(writer.xdmf_path()) == std::vector<double>{1.5, 2.0});
  CHECK(raw_dataset(writer.file_path(10), "/fields/p").values == std::vector<double>{5.0, 6.0});
}

TEST_CASE("a wrong field is refused with its name and what was expected", "[io][field][errors]") {
  TemporaryDirectory directory;
  const RectilinearGrid grid{graded_nodes(0.0, 0.1, 1.2, 4), graded_nodes(0.0, 0.1, 1.2, 3), {}};  // 4 x 3 cells
  FieldWriter writer(directory.path(), "bed", grid);
  Snapshot snapshot = writer.begin(0.0, 0);

  CHECK_THROWS_AS(snapshot.add_cell_field("eps_f", "1", std::vector<double>(11)), std::invalid_argument);
  CHECK_THROWS_WITH(snapshot.add_cell_field("eps_f", "1", std::vector<double>(11)),
                    Catch::Contains("field eps_f") && Catch::Contains("11 values given, expected 12") &&
                        Catch::Contains("(3, 4)"));
  CHECK_THROWS_WITH(snapshot.add_face_field(Axis::x, "u_f", "m/s", std::vector<double>(12)),
                    Catch::Contains("field u_f") && Catch::Contains("expected 15") && Catch::Contains("x-face"));
  CHECK_THROWS_WITH(snapshot.add_face_field(Axis::y, "v_f", "m/s", std::vector<double>(12)),
                    Catch::Contains("field v_f") && Catch::Contains("expected 16"));
  CHECK_THROWS_WITH(snapshot.add_face_field(Axis::z, "w_f", "m/s", std::vector<double>(12)),
                    Catch::Contains("field w_f") && Catch::Contains("no z-faces"));
  CHECK_THROWS_WITH(snapshot.add_cell_field("eps f", "1", std::vector<double>(12)), Catch::Contains("\"eps f\""));
  CHECK_THROWS_WITH(snapshot.add_cell_field("eps_f", "", std::vector<double>(12)),
                    Catch::Contains("field eps_f") && Catch::Contains("units"));

  snapshot.add_cell_field("eps_f", "1", std::vector<double>(12, 0.4));
  CHECK_THROWS_WITH(snapshot.add_cell_field("eps_f", "1", std::vector<double>(12)),
                    Catch::Contains("field eps_f") && Catch::Contains("already written"));
  // The cell copy of a face field takes the plain name, so it collides too.
  CHECK_THROWS_WITH(snapshot.add_face_field(Axis::x, "eps_f", "1", std::vector<double>(15)),
                    Catch::Contains("already written"));
  snapshot.finish();
  CHECK_THROWS_AS(snapshot.add_cell_field("p", "Pa", std::vector<double>(12)), std::logic_error);
  CHECK_THROWS_AS(snapshot.finish(), std::logic_error);

  CHECK_THROWS_AS(writer.begin(0.0, -1), std::invalid_argument);
  CHECK_THROWS_AS(FieldWriter(directory.path(), "a/b", grid), std::invalid_argument);
  CHECK_THROWS_AS(FieldWriter(directory.path(), "bed", RectilinearGrid{{1.0, 0.0}, {0.0, 1.0}, {}}),
                  std::invalid_argument);
}

TEST_CASE("an output dropped unfinished leaves no file behind", "[io][field]") {
  TemporaryDirectory directory;
  const RectilinearGrid grid{{0.0, 1.0}, {0.0, 1.0}, {}};
  FieldWriter writer(directory.path(), "bed", grid);
  {
    Snapshot snapshot = writer.begin(1.0, 3);
    snapshot.add_cell_field("p", "Pa", std::vector<double>{1.0});
    CHECK(fs::exists(directory.path() / "bed_000003.h5.part"));
  }
  CHECK(fs::is_empty(directory.path()));
  CHECK(writer.output_count() == 0);
  // A refused field propagates out of the chain and the output goes with it.
  CHECK_THROWS_AS(writer.begin(1.0, 3).add_cell_field("p", "Pa", std::vector<double>{1.0, 2.0}).finish(),
                  std::invalid_argument);
  CHECK(fs::is_empty(directory.path()));
}

TEST_CASE("HDF5 failures name the file and the dataset", "[io][field][errors]") {
  TemporaryDirectory directory;
  const RectilinearGrid grid{{0.0, 1.0}, {0.0, 1.0}, {}};
  FieldWriter writer(directory.path(), "bed", grid);
  const fs::path file = writer.begin(0.0, 0).add_cell_field("p", "Pa", std::vector<double>{1.0}).finish();

  CHECK_THROWS_AS(read_field(file, "eps_f"), std::runtime_error);
  CHECK_THROWS_WITH(read_field(file, "eps_f"), Catch::Contains(file.string()) && Catch::Contains("/fields/eps_f"));
  CHECK_THROWS_WITH(read_attribute_double(file, "no_such_attribute"), Catch::Contains("no_such_attribute"));
  CHECK_THROWS_WITH(read_field(directory.path() / "missing.h5", "p"), Catch::Contains("missing.h5"));

  // Writing: something that is not ours stands where the output is written.
  const fs::path blocked = directory.path() / "bed_000005.h5.part";
  fs::create_directory(blocked);
  CHECK_THROWS_AS(writer.begin(0.5, 5), std::runtime_error);
  CHECK_THROWS_WITH(writer.begin(0.5, 5), Catch::Contains(blocked.string()) && Catch::Contains("create the file"));
  CHECK(fs::is_directory(blocked));  // and it is left alone
}

TEST_CASE("a restarted run keeps the earlier outputs up to its restart step", "[io][field][restart]") {
  TemporaryDirectory directory;
  const RectilinearGrid grid{graded_nodes(0.0, 0.1, 1.2, 3), graded_nodes(0.0, 0.1, 0.9, 2), {}};
  const std::vector<double> cells = distinct_values(grid.cell_count(), 1.0);
  const std::vector<double> faces = distinct_values(grid.face_count(Axis::x), 1.0);
  {
    FieldWriter first(directory.path(), "bed", grid);
    for (long step : {0L, 10L, 20L})
      first.begin(0.01 * static_cast<double>(step), step)
          .add_cell_field("eps_f", "1", cells)
          .add_face_field(Axis::x, "u_f", "m/s", faces)
          .finish();
  }
  FieldWriter restarted(directory.path(), "bed", grid);
  CHECK(restarted.keep_earlier_outputs(15) == 2);
  CHECK(xmf_times(restarted.xdmf_path()) == std::vector<double>{0.0, 0.1});
  CHECK_FALSE(fs::exists(restarted.file_path(20)));  // after the restart step: written again, or not at all
  CHECK(fs::exists(restarted.file_path(10)));
  restarted.begin(0.2, 20).add_cell_field("eps_f", "1", cells).add_face_field(Axis::x, "u_f", "m/s", faces).finish();
  CHECK(xmf_times(restarted.xdmf_path()) == std::vector<double>{0.0, 0.1, 0.2});
  // The kept grids list the same cell fields as the new one, raw face data excluded.
  const std::string xml = read_text(restarted.xdmf_path());
  CHECK(elements(xml, "Attribute").size() == 6);
  CHECK(xml.find("u_f_xface") == std::string::npos);
  check_data_items_match_files(restarted.xdmf_path());

  const RectilinearGrid other{graded_nodes(0.0, 0.1, 1.3, 3), graded_nodes(0.0, 0.1, 0.9, 2), {}};
  FieldWriter elsewhere(directory.path(), "bed", other);
  CHECK_THROWS_WITH(elsewhere.keep_earlier_outputs(15), Catch::Contains("another grid"));
}

TEST_CASE("particles: positions and fields read back bit-exact, XDMF Polyvertex series", "[io][particles]") {
  TemporaryDirectory directory;
  const std::size_t count = 5;
  const std::vector<double> positions = distinct_values(3 * count, 0.3);
  const std::vector<double> radius = distinct_values(count, 1e-3);
  const std::vector<double> velocity = distinct_values(3 * count, -0.2);

  ParticleWriter writer(directory.path(), "sand");
  const fs::path file = writer.begin(0.5, 40, positions)
                            .add_scalar_field("radius", "m", radius)
                            .add_vector_field("velocity", "m/s", velocity)
                            .finish();
  writer.begin(0.75, 60, positions).add_scalar_field("radius", "m", radius).finish();

  CHECK(raw_double_attribute(file, "time") == 0.5);
  CHECK(raw_integer_attribute(file, "step") == 40);
  CHECK(raw_string_attribute(file, "/", "program") == "quicksand");
  const RawDataset position = raw_dataset(file, "/particles/position");
  CHECK(position.dims == std::vector<hsize_t>{count, 3});
  CHECK(position.values == positions);
  CHECK(raw_string_attribute(file, "/particles/position", "units") == "m");
  CHECK(raw_dataset(file, "/particles/vertex").values == std::vector<double>{0, 1, 2, 3, 4});
  const RawDataset r = raw_dataset(file, "/fields/radius");
  CHECK(r.dims == std::vector<hsize_t>{count});
  CHECK(r.values == radius);
  CHECK(raw_string_attribute(file, "/fields/radius", "centring") == "particle");
  const RawDataset v = raw_dataset(file, "/fields/velocity");
  CHECK(v.dims == std::vector<hsize_t>{count, 3});
  CHECK(v.values == velocity);
  CHECK(raw_string_attribute(file, "/fields/velocity", "units") == "m/s");

  CHECK(xmf_times(writer.xdmf_path()) == std::vector<double>{0.5, 0.75});
  const std::string xml = read_text(writer.xdmf_path());
  for (const std::string& topology : elements(xml, "Topology")) {
    CHECK(attribute_of(topology, "TopologyType") == "Polyvertex");
    CHECK(attribute_of(topology, "NumberOfElements") == "5");
  }
  CHECK(data_items(xml).front().dataset == "/particles/vertex");
  CHECK(data_items(xml).front().dimensions == std::vector<std::size_t>{count});
  for (const std::string& geometry : elements(xml, "Geometry")) CHECK(attribute_of(geometry, "GeometryType") == "XYZ");
  const std::vector<std::string> attributes = elements(xml, "Attribute");
  REQUIRE(attributes.size() == 3);
  CHECK(attribute_of(attributes[0], "AttributeType") == "Scalar");
  CHECK(attribute_of(attributes[1], "Name") == "velocity");
  CHECK(attribute_of(attributes[1], "AttributeType") == "Vector");
  CHECK(attribute_of(attributes[1], "Center") == "Node");
  check_data_items_match_files(writer.xdmf_path());

  CHECK_THROWS_WITH(writer.begin(1.0, 80, std::vector<double>(7)), Catch::Contains("three per particle"));
  ParticleSnapshot snapshot = writer.begin(1.0, 80, positions);
  CHECK_THROWS_WITH(snapshot.add_scalar_field("radius", "m", std::vector<double>(4)),
                    Catch::Contains("field radius") && Catch::Contains("expected 5"));
  CHECK_THROWS_WITH(snapshot.add_vector_field("velocity", "m/s", std::vector<double>(5)),
                    Catch::Contains("field velocity") && Catch::Contains("expected 15"));

  // No particles yet (an inflow that has not begun) is a valid, empty output.
  const fs::path empty = writer.begin(2.0, 100, {}).add_scalar_field("radius", "m", {}).finish();
  CHECK(raw_dataset(empty, "/particles/position").dims == std::vector<hsize_t>{0, 3});

  ParticleWriter restarted(directory.path(), "sand");
  CHECK(restarted.keep_earlier_outputs(60) == 2);
  CHECK(xmf_times(restarted.xdmf_path()) == std::vector<double>{0.5, 0.75});
  check_data_items_match_files(restarted.xdmf_path());
}
