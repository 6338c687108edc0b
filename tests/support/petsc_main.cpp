// Tests that call PETSc run inside one PETSc session (PETSc options may follow the Catch2 ones
// after `--`, e.g. `test_solver -- -pressure_ksp_monitor`).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <vector>

#include "quicksand/petsc.hpp"

int main(int argc, char** argv) {
  int catch_argc = argc;
  int petsc_argc = 1;
  std::vector<char*> petsc_argv{argv[0]};
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--") {
      catch_argc = i;
      for (int j = i + 1; j < argc; ++j) petsc_argv.push_back(argv[j]);
      petsc_argc = static_cast<int>(petsc_argv.size());
      break;
    }
  petsc_argv.push_back(nullptr);
  char** petsc_args = petsc_argv.data();
  quicksand::PetscSession petsc(&petsc_argc, &petsc_args);
  return Catch::Session().run(catch_argc, argv);
}
