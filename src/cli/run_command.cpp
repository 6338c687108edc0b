// `quicksand run SCENE.toml [--model tfm|cfd-dem] [--end T] [--threads N] [--overwrite | --restart] [--quiet] [-- PETSc options...]`:
// run a scene and write its outputs. Exit codes: 0 done; 2 bad input (the scene, the command
// line, an output directory holding an earlier run), before any step, or an output directory
// that stops taking the run's files while it runs (a full disk); 3 the run gave up (the
// time step fell below dt_min), its last good state written. --restart continues the run in the
// scene's output directory from its checkpoint.
#include <charconv>
#include <cmath>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "quicksand/coupling/run_cfd_dem.hpp"
#include "quicksand/errors.hpp"
#include "quicksand/petsc.hpp"
#include "quicksand/run/engine.hpp"
#include "quicksand/scene/scene.hpp"
#include "quicksand/tfm/run_two_fluid.hpp"

namespace quicksand::cli {
namespace {

constexpr int gave_up_exit_code = 3;
constexpr const char* usage_text =
    "usage: quicksand run SCENE.toml [--model tfm|cfd-dem] [--end T] [--threads N] [--overwrite | --restart] [--quiet] [-- PETSc options...]\n";

std::optional<double> parse_time(const std::string& text) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || !std::isfinite(value) || value <= 0.0) return std::nullopt;
  return value;
}

}  // namespace

int run_command(const std::vector<std::string>& arguments) {
  std::string file;
  std::optional<scene::Model> model;
  RunOptions options;
  std::vector<std::string> petsc_arguments{"quicksand"};
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& argument = arguments[i];
    if (argument == "--") {
      petsc_arguments.insert(petsc_arguments.end(), arguments.begin() + static_cast<std::ptrdiff_t>(i) + 1, arguments.end());
      break;
    }
    if (argument == "--model") {
      if (i + 1 == arguments.size() || !(model = scene::model_from_name(arguments[i + 1]))) {
        std::cerr << "quicksand run: --model takes \"tfm\" or \"cfd-dem\"\n";
        return input_error_exit_code;
      }
      ++i;
    } else if (argument == "--end") {
      if (i + 1 == arguments.size() || !(options.end_time = parse_time(arguments[i + 1]))) {
        std::cerr << "quicksand run: --end takes the time to stop at, a number of seconds > 0"
                  << (i + 1 < arguments.size() ? " (got \"" + arguments[i + 1] + "\")" : std::string()) << "\n";
        return input_error_exit_code;
      }
      ++i;
    } else if (argument == "--threads") {
      int threads = 0;
      const std::string value = i + 1 < arguments.size() ? arguments[i + 1] : std::string();
      const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), threads);
      if (value.empty() || error != std::errc{} || end != value.data() + value.size() || threads < 1 || threads > 256) {
        std::cerr << "quicksand run: --threads takes the DEM's thread count, a whole number from 1 to 256"
                  << (value.empty() ? std::string() : " (got \"" + value + "\")") << "\n";
        return input_error_exit_code;
      }
      options.threads = threads;
      ++i;
    } else if (argument == "--overwrite") {
      options.overwrite = true;
    } else if (argument == "--restart") {
      options.restart = true;
    } else if (argument == "--quiet") {
      options.quiet = true;
    } else if (argument.size() > 1 && argument[0] == '-') {
      std::cerr << "quicksand run: unknown option \"" << argument << "\" (PETSc options go after \"--\")\n" << usage_text;
      return input_error_exit_code;
    } else if (file.empty()) {
      file = argument;
    } else {
      std::cerr << "quicksand run: one scene file at a time (got \"" << file << "\" and \"" << argument << "\")\n";
      return input_error_exit_code;
    }
  }
  if (file.empty()) {
    std::cerr << usage_text;
    return input_error_exit_code;
  }
  if (options.overwrite && options.restart) {
    std::cerr << "quicksand run: --overwrite removes the outputs that --restart continues; give one of them\n" << usage_text;
    return input_error_exit_code;
  }

  // PETSc reads the options after "--" (-pressure_ksp_monitor, -log_view, ...); the strings
  // outlive the session, which keeps pointers to them.
  std::vector<char*> petsc_argv;
  for (std::string& a : petsc_arguments) petsc_argv.push_back(a.data());
  petsc_argv.push_back(nullptr);
  int petsc_argc = static_cast<int>(petsc_arguments.size());
  char** petsc_args = petsc_argv.data();
  PetscSession session(&petsc_argc, &petsc_args);
  int rank = 0;
  QS_CHECK(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  auto report = [rank](std::ostream& stream, const std::string& text) {
    if (rank == 0) stream << text << std::flush;
  };

  std::string output_directory;
  try {
    const scene::Scene s = scene::load_scene(file, model);
    output_directory = s.output.directory.string();
    const std::string summary = s.model == scene::Model::cfd_dem ? coupling::run_cfd_dem(s, options) : tfm::run_two_fluid(s, options);
    report(std::cout, "summary: " + summary + "\n");
    return 0;
  } catch (const InputError& error) {
    report(std::cerr, std::string(error.what()) + "\n");
    return input_error_exit_code;
  } catch (const run::RunGaveUp& failure) {
    report(std::cout, "summary: " + failure.summary + "\n");
    report(std::cerr, std::string("quicksand run: ") + failure.what() + "\n");
    return gave_up_exit_code;
  } catch (const OutputError& failure) {
    // The directory took the run's first files and then stopped taking them (a full disk, a
    // directory removed): what was written stays, and the run stops.
    report(std::cerr, file + " [output.directory] \"" + output_directory + "\": the run's outputs can no longer be written (" +
                          failure.what() + "); the run stopped. Allowed: a directory with room for the run's files for as long as it lasts\n");
    return input_error_exit_code;
  } catch (const NumericalFailure& failure) {
    report(std::cerr, std::string("quicksand run: ") + failure.what() + "\n");
    return gave_up_exit_code;
  }
}

}  // namespace quicksand::cli
