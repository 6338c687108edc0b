#pragma once
// A run's complete state at one time, so that `quicksand run SCENE --restart` continues it from
// there: one HDF5 file, <output.directory>/checkpoint.h5, holding
//   /run/<name>     the run's numbers (double arrays, integers among them exactly) and texts
//                   (one string each): the time controller, the protocol, the scene it ran, ...
//   /state/<name>   the distributed fields, each as PETSc writes a DMDA vector (natural order,
//                   the dof of a point together), read back on any number of ranks.
// The file is written under checkpoint.h5.part and renamed over the last one when complete, so
// a run killed while it writes leaves the previous checkpoint as the latest, whole.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "quicksand/petsc.hpp"
#include "quicksand/scene/scene.hpp"

namespace quicksand::io {

// The small part of a checkpoint: named number arrays and texts, the same on every rank.
class CheckpointRecord {
 public:
  void set(const std::string& name, std::vector<double> values) { numbers_[name] = std::move(values); }
  void set(const std::string& name, double value) { numbers_[name] = {value}; }
  void set_text(const std::string& name, std::string text) { texts_[name] = std::move(text); }

  // Throw std::runtime_error naming the file and the entry when it is missing (or, for number(),
  // not a single value): a checkpoint of another version, or of another engine.
  const std::vector<double>& numbers(const std::string& name) const;
  double number(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  bool has(const std::string& name) const { return numbers_.contains(name) || texts_.contains(name); }

  const std::map<std::string, std::vector<double>>& all_numbers() const { return numbers_; }
  const std::map<std::string, std::string>& all_texts() const { return texts_; }
  std::filesystem::path file;  // where it was read from (for messages); empty while written

 private:
  std::map<std::string, std::vector<double>> numbers_;
  std::map<std::string, std::string> texts_;
};

// A distributed field of a checkpoint, under its name in /state.
struct CheckpointVector {
  std::string name;
  Vec vector;
};

std::filesystem::path checkpoint_path(const std::filesystem::path& output_directory);

// Writes the checkpoint (rank 0 the record, every rank its part of the vectors) and renames it
// into place. Collective. Throws std::runtime_error naming the file when a write fails.
void write_checkpoint(const std::filesystem::path& path, MPI_Comm comm, const CheckpointRecord& record,
                      const std::vector<CheckpointVector>& vectors);

// The record, read on rank 0 and sent to every rank. Collective.
CheckpointRecord read_checkpoint_record(const std::filesystem::path& path, MPI_Comm comm);
// Fills each vector from its dataset; the vectors must have the layout they were written with
// (the same DMDA). Collective.
void read_checkpoint_vectors(const std::filesystem::path& path, MPI_Comm comm, const std::vector<CheckpointVector>& vectors);

// A run's checkpoint begins with the engine that wrote it ("engine"), the resolved scene it ran
// ("scene", scene::to_toml) and the time it holds ("time" [s]).
CheckpointRecord run_checkpoint_record(const scene::Scene& scene, const std::string& engine, double time);
// The checkpoint in the scene's output directory to restart from, once it is known to be this
// engine's, of this scene (only time.end may differ) and before `end`; otherwise an InputError
// (key --restart) that names the file and each setting that differs. Collective.
CheckpointRecord read_run_checkpoint(const scene::Scene& scene, const std::string& engine, double end, MPI_Comm comm);

}  // namespace quicksand::io
