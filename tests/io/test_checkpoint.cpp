// The checkpoint file: its record (numbers and texts) and its distributed vectors read back
// exactly; a checkpoint replaces the last one only when complete; a missing entry is named.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "../support/temporary_directory.hpp"
#include "quicksand/io/checkpoint.hpp"
#include "quicksand/petsc.hpp"

using namespace quicksand;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// A 5 x 3 DMDA with 2 dof and its global vector, values that tell every entry apart.
struct Field {
  Field() {
    QS_CHECK(DMDACreate2d(PETSC_COMM_WORLD, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_BOX, 5, 3, PETSC_DECIDE, PETSC_DECIDE, 2, 1,
                          nullptr, nullptr, dm.out()));
    QS_CHECK(DMSetUp(dm));
    QS_CHECK(DMCreateGlobalVector(dm, vector.out()));
  }
  void fill(double offset) {
    PetscInt first = 0, last = 0;
    QS_CHECK(VecGetOwnershipRange(vector, &first, &last));
    for (PetscInt i = first; i < last; ++i) {
      const double value = offset + std::sqrt(static_cast<double>(i) + 2.0) / 3.0;  // not round in binary
      QS_CHECK(VecSetValue(vector, i, value, INSERT_VALUES));
    }
    QS_CHECK(VecAssemblyBegin(vector));
    QS_CHECK(VecAssemblyEnd(vector));
  }
  std::vector<double> values() const {
    const PetscScalar* data = nullptr;
    PetscInt size = 0;
    QS_CHECK(VecGetLocalSize(vector, &size));
    QS_CHECK(VecGetArrayRead(vector, &data));
    std::vector<double> copy(data, data + size);
    QS_CHECK(VecRestoreArrayRead(vector, &data));
    return copy;
  }
  OwnedDm dm;
  OwnedVec vector;
};

}  // namespace

TEST_CASE("a checkpoint's record and vectors read back exactly", "[io][checkpoint]") {
  testing::TemporaryDirectory directory("quicksand_checkpoint");
  const fs::path path = io::checkpoint_path(directory.path());
  CHECK(path.filename() == "checkpoint.h5");

  io::CheckpointRecord record;
  record.set("time", 0.1 + 0.2);  // 0.30000000000000004: any rounding would show
  record.set("step", 123456789.0);
  record.set("history", std::vector<double>{1.0 / 3.0, -0.0, std::numeric_limits<double>::denorm_min(), 1e300});
  record.set("nothing", std::vector<double>{});
  const std::string long_text(100000, 'x');  // beyond an HDF5 attribute's 64 KiB
  record.set_text("scene", "title = \"a\"\n[time]\nend = 0.25\n" + long_text);
  record.set_text("empty", "");
  Field a, b;
  a.fill(0.0);
  b.fill(10.0);
  io::write_checkpoint(path, PETSC_COMM_WORLD, record, {{"a", a.vector}, {"b", b.vector}});
  CHECK(fs::exists(path));
  CHECK_FALSE(fs::exists(fs::path(path.string() + ".part")));

  const io::CheckpointRecord read = io::read_checkpoint_record(path, PETSC_COMM_WORLD);
  CHECK(read.number("time") == 0.1 + 0.2);
  CHECK(read.number("step") == 123456789.0);
  CHECK(read.numbers("history") == record.numbers("history"));
  CHECK(std::signbit(read.numbers("history")[1]));
  CHECK(read.numbers("nothing").empty());
  CHECK(read.text("scene") == record.text("scene"));
  CHECK(read.text("empty").empty());
  CHECK(read.file == path);

  Field a_read, b_read;
  io::read_checkpoint_vectors(path, PETSC_COMM_WORLD, {{"a", a_read.vector}, {"b", b_read.vector}});
  CHECK(a_read.values() == a.values());
  CHECK(b_read.values() == b.values());

  // Missing entries are named with the file.
  CHECK_THROWS_WITH(read.number("dt"), Contains(path.string()) && Contains("/run/dt"));
  CHECK_THROWS_WITH(read.number("history"), Contains("holds 4 values, not one"));
  CHECK_THROWS_WITH(read.text("engine"), Contains("/run/engine"));
  Field c;
  CHECK_THROWS_WITH(io::read_checkpoint_vectors(path, PETSC_COMM_WORLD, {{"c", c.vector}}), Contains("/state/c"));
}

TEST_CASE("a new checkpoint replaces the last only once it is complete", "[io][checkpoint]") {
  testing::TemporaryDirectory directory("quicksand_checkpoint");
  const fs::path path = io::checkpoint_path(directory.path());
  Field field;
  field.fill(1.0);
  io::CheckpointRecord first;
  first.set("time", 1.0);
  io::write_checkpoint(path, PETSC_COMM_WORLD, first, {{"f", field.vector}});

  // A write that fails (here its temporary file cannot be made: a folder holds the name) leaves
  // the first checkpoint as it was, and says which file.
  const fs::path part = path.string() + ".part";
  fs::create_directory(part);
  io::CheckpointRecord second;
  second.set("time", 2.0);
  CHECK_THROWS_WITH(io::write_checkpoint(path, PETSC_COMM_WORLD, second, {{"f", field.vector}}), Contains(part.string()));
  CHECK(io::read_checkpoint_record(path, PETSC_COMM_WORLD).number("time") == 1.0);
  fs::remove(part);

  io::write_checkpoint(path, PETSC_COMM_WORLD, second, {{"f", field.vector}});
  CHECK(io::read_checkpoint_record(path, PETSC_COMM_WORLD).number("time") == 2.0);
}
