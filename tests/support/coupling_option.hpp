#pragma once
// The solver tests run once with each scene's own outer coupling, and once more with the PETSc
// options `-test_coupling segregated`, `-test_coupling coupled` and `-test_coupling coupled-ilu` and
// `-test_coupling coupled-multigrid` (the coupled iteration with coupled_preconditioner = "ilu" or
// "multigrid"; or anderson) after `--`, which overrides it in every scene
// they parse: each verification holds for every coupling (tests/CMakeLists.txt registers the runs).
#include <petscsys.h>

#include <stdexcept>
#include <string>
#include <string_view>

#include "quicksand/scene/scene.hpp"

namespace quicksand::testing {

inline scene::Scene with_test_coupling(scene::Scene s) {
  char name[64] = "";
  PetscBool given = PETSC_FALSE;
  PetscOptionsGetString(nullptr, nullptr, "-test_coupling", name, sizeof name, &given);
  if (given == PETSC_TRUE) {
    const std::string coupling(name);
    if (coupling == "segregated")
      s.numerics.coupling = scene::OuterCoupling::segregated;
    else if (coupling == "anderson")
      s.numerics.coupling = scene::OuterCoupling::anderson;
    else if (coupling == "coupled" || coupling == "coupled-ilu" || coupling == "coupled-multigrid")
      s.numerics.coupling = scene::OuterCoupling::coupled;
    else
      throw std::invalid_argument("-test_coupling " + coupling + ": segregated, anderson, coupled, coupled-ilu or coupled-multigrid");
    s.numerics.coupled_preconditioner = coupling == "coupled-ilu"         ? scene::CoupledPreconditioner::ilu
                                        : coupling == "coupled-multigrid" ? scene::CoupledPreconditioner::multigrid
                                                                          : scene::CoupledPreconditioner::lu;
  }
  return s;
}

// parse_scene, with the test run's coupling.
inline scene::Scene parse_test_scene(std::string_view text, const std::string& file_name) {
  return with_test_coupling(scene::parse_scene(text, file_name));
}

}  // namespace quicksand::testing
