// XDMF text for the field and particle outputs: the light metadata that lets ParaView and VisIt
// read the .h5 files as one time series. The heavy data stays in the .h5; the .xmf names each
// dataset relative to its own folder, so an output folder can be moved as a whole.
#include <charconv>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "quicksand/errors.hpp"
#include "quicksand/io/field_writer.hpp"

namespace quicksand::io::detail {
namespace {

// Shortest text that reads back as the same double.
void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_dimensions(std::string& out, const std::vector<std::size_t>& shape) {
  for (std::size_t axis = 0; axis < shape.size(); ++axis) {
    if (axis > 0) out += ' ';
    out += std::to_string(shape[axis]);
  }
}

// A DataItem reading a whole dataset of doubles from an .h5 beside the .xmf.
void append_data_item(std::string& out, const char* indent, const std::vector<std::size_t>& shape,
                      const std::string& file_name, const std::string& dataset) {
  out += indent;
  out += "<DataItem Dimensions=\"";
  append_dimensions(out, shape);
  out += "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">";
  out += file_name + ":" + dataset;
  out += "</DataItem>\n";
}

void append_grid_opening(std::string& out, const std::string& file_name, double time, long step) {
  const std::string name = file_name.substr(0, file_name.rfind('.'));
  out += "      <Grid Name=\"" + name + "\" GridType=\"Uniform\">\n";
  out += "        <Time Value=\"";
  append_number(out, time);
  out += "\"/>\n";
  out += "        <Information Name=\"step\" Value=\"" + std::to_string(step) + "\"/>\n";
}

void append_attribute(std::string& out, const XdmfArray& array, const char* type, const char* center,
                      const std::string& file_name) {
  out += "        <Attribute Name=\"" + array.name + "\" AttributeType=\"" + type + "\" Center=\"" + center +
         "\">\n";
  append_data_item(out, "          ", array.shape, file_name, array.dataset);
  out += "        </Attribute>\n";
}

}  // namespace

std::string xdmf_rect_mesh_grid(const RectilinearGrid& grid, const std::string& file_name, double time,
                                long step, const std::vector<XdmfArray>& cell_fields) {
  const bool three_d = grid.dimension() == 3;
  std::string out;
  append_grid_opening(out, file_name, time, step);
  out += three_d ? "        <Topology TopologyType=\"3DRectMesh\" Dimensions=\""
                 : "        <Topology TopologyType=\"2DRectMesh\" Dimensions=\"";
  append_dimensions(out, grid.node_shape());
  out += "\"/>\n";
  // VXVY(VZ) lists the x coordinates first, although Dimensions runs slowest axis (z) first.
  out += three_d ? "        <Geometry GeometryType=\"VXVYVZ\">\n" : "        <Geometry GeometryType=\"VXVY\">\n";
  append_data_item(out, "          ", {grid.x_nodes.size()}, file_name, "/grid/x_nodes");
  append_data_item(out, "          ", {grid.y_nodes.size()}, file_name, "/grid/y_nodes");
  if (three_d) append_data_item(out, "          ", {grid.z_nodes.size()}, file_name, "/grid/z_nodes");
  out += "        </Geometry>\n";
  for (const XdmfArray& field : cell_fields) append_attribute(out, field, "Scalar", "Cell", file_name);
  out += "      </Grid>\n";
  return out;
}

std::string xdmf_polyvertex_grid(std::size_t particle_count, const std::string& file_name, double time,
                                 long step, const std::vector<XdmfArray>& fields) {
  std::string out;
  append_grid_opening(out, file_name, time, step);
  // The Xdmf3 readers build no cells from a Polyvertex without its connectivity.
  out += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(particle_count) +
         "\" NodesPerElement=\"1\">\n";
  out += "          <DataItem Dimensions=\"" + std::to_string(particle_count) +
         "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" + file_name + ":/particles/vertex</DataItem>\n";
  out += "        </Topology>\n";
  out += "        <Geometry GeometryType=\"XYZ\">\n";
  append_data_item(out, "          ", {particle_count, 3}, file_name, "/particles/position");
  out += "        </Geometry>\n";
  for (const XdmfArray& field : fields)
    append_attribute(out, field, field.shape.size() == 2 ? "Vector" : "Scalar", "Node", file_name);
  out += "      </Grid>\n";
  return out;
}

TemporalCollection::TemporalCollection(std::filesystem::path xmf_path, std::string name)
    : path_(std::move(xmf_path)), name_(std::move(name)) {}

void TemporalCollection::put(const std::string& file_name, std::string grid_xml) {
  for (Entry& entry : grids_) {
    if (entry.file_name == file_name) {
      entry.grid_xml = std::move(grid_xml);
      return;
    }
  }
  grids_.push_back({file_name, std::move(grid_xml)});
}

void TemporalCollection::write() const {
  std::string text =
      "<?xml version=\"1.0\" ?>\n"
      "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"2.0\">\n"
      "  <Domain>\n"
      "    <Grid Name=\"" + name_ + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry& entry : grids_) text += entry.grid_xml;
  text +=
      "    </Grid>\n"
      "  </Domain>\n"
      "</Xdmf>\n";

  // Readers see the old list or the new one, never half of one: rename replaces a file atomically.
  std::filesystem::path temporary = path_;
  temporary += ".part";
  {
    errno = 0;
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    file.write(text.data(), static_cast<std::streamsize>(text.size()));
    file.close();
    if (!file) {
      const std::string reason = errno != 0 ? std::strerror(errno) : "write failed";
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw OutputError("cannot write " + temporary.string() + ": " + reason);
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path_, error);
  if (error) {
    const std::string reason = error.message();
    std::filesystem::remove(temporary, error);
    throw OutputError("cannot replace " + path_.string() + " by " + temporary.string() + ": " + reason);
  }
}

}  // namespace quicksand::io::detail
