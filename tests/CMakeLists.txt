find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(quicksand_catch_main OBJECT catch_main.cpp)
target_link_libraries(quicksand_catch_main PUBLIC Catch2::Catch2)

# The main of the test folders whose tests call PETSc: one PETSc session around all of them.
add_library(quicksand_petsc_main OBJECT support/petsc_main.cpp)
target_link_libraries(quicksand_petsc_main PUBLIC Catch2::Catch2 quicksand_core)

# One test executable per folder: tests/<folder>/*.cpp, linked to the lowest layer it needs
# (the closures tests see no PETSc). PETSC: the tests run inside a PETSc session.
function(quicksand_test_folder folder library)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if("${ARGN}" STREQUAL "PETSC")
    list(APPEND sources $<TARGET_OBJECTS:quicksand_petsc_main>)
  else()
    list(APPEND sources $<TARGET_OBJECTS:quicksand_catch_main>)
  endif()
  add_executable(test_${folder} ${sources})
  target_link_libraries(test_${folder} PRIVATE ${library} Catch2::Catch2)
  target_compile_options(test_${folder} PRIVATE ${QUICKSAND_WARNINGS})
  target_compile_definitions(test_${folder} PRIVATE
    QUICKSAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    QUICKSAND_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    QUICKSAND_EXECUTABLE="$<TARGET_FILE:quicksand>")
  add_dependencies(test_${folder} quicksand)
  # A name that does not reach Catch whole (CMake splits a ';' out of it) matches no test case
  # and would pass without running: refused.
  catch_discover_tests(test_${folder} TEST_PREFIX "${folder}: " PROPERTIES FAIL_REGULAR_EXPRESSION "No test cases matched")
endfunction()

quicksand_test_folder(closures quicksand_closures)
quicksand_test_folder(scene quicksand_core)
quicksand_test_folder(io quicksand_core PETSC)
quicksand_test_folder(cli quicksand_core)
quicksand_test_folder(numerics quicksand_core)
quicksand_test_folder(solver quicksand_core PETSC)
quicksand_test_folder(run quicksand_core)
quicksand_test_folder(coupling quicksand_core PETSC)
quicksand_test_folder(dem quicksand_core)
quicksand_test_folder(protocol quicksand_core)

# The two-fluid cases once more with the segregated outer coupling in every scene (the scenes'
# own is anderson): each verification holds for every coupling (tests/support/coupling_option.hpp).
catch_discover_tests(test_solver TEST_SPEC "[tfm]" TEST_PREFIX "solver, segregated: " EXTRA_ARGS -- -test_coupling segregated
                     PROPERTIES FAIL_REGULAR_EXPRESSION "No test cases matched")
# And with the coupled iteration (every equation of a sweep solved as one system).
catch_discover_tests(test_solver TEST_SPEC "[tfm]" TEST_PREFIX "solver, coupled: " EXTRA_ARGS -- -test_coupling coupled
                     PROPERTIES FAIL_REGULAR_EXPRESSION "No test cases matched")
# And the coupled iteration's system on GMRES with ILU(2) and on algebraic multigrid
# (numerics.coupled_preconditioner = "ilu" and "multigrid").
foreach(preconditioner ilu multigrid)
  catch_discover_tests(test_solver TEST_SPEC "[tfm]" TEST_PREFIX "solver, coupled-${preconditioner}: "
                       EXTRA_ARGS -- -test_coupling coupled-${preconditioner}
                       PROPERTIES FAIL_REGULAR_EXPRESSION "No test cases matched")
endforeach()

# The solver on two MPI ranks, against itself on one (the [mpi] cases compare the two).
add_test(NAME "solver: two MPI ranks match the serial run"
         COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:test_solver> "[mpi]")
add_test(NAME "solver, segregated: two MPI ranks match the serial run"
         COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:test_solver> "[mpi]" -- -test_coupling segregated)
add_test(NAME "solver, coupled: two MPI ranks match the serial run"
         COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:test_solver> "[mpi]" -- -test_coupling coupled)
foreach(preconditioner ilu multigrid)
  add_test(NAME "solver, coupled-${preconditioner}: two MPI ranks match the serial run"
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:test_solver> "[mpi]"
                   -- -test_coupling coupled-${preconditioner})
endforeach()

# A mesh that cannot be split over the ranks is refused on every rank alike (before, the ranks
# with too few points failed in DMSetUp while the others waited for them for ever).
add_test(NAME "run: a mesh too small for two MPI ranks is refused, not left hanging"
         COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:quicksand> run
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/too_few_cells_for_two_ranks.toml --overwrite
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties("run: a mesh too small for two MPI ranks is refused, not left hanging" PROPERTIES
  TIMEOUT 60
  PASS_REGULAR_EXPRESSION "too_few_cells_for_two_ranks.toml:8:9 \\[mesh.cells\\] \\[1, 1\\]: the mesh cannot be split over 2 MPI ranks")
