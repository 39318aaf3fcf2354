# Beam FEM structure solver (MPS-FEM paper, sec. 2.2): library, executable, tests.
add_library(mpsfem_structure
  src/beam_element.cpp
  src/beam_model.cpp
  src/damping.cpp
  src/assembly.cpp
  src/system.cpp
  src/sparse_cholesky.cpp
  src/newmark.cpp
  src/static_solver.cpp
  src/modal.cpp
  src/energy.cpp
  src/load.cpp
  src/structure_case.cpp
  src/structure_solver.cpp)
target_include_directories(mpsfem_structure PUBLIC include)
target_link_libraries(mpsfem_structure PUBLIC Eigen3::Eigen mpsfem_case PRIVATE cholmod fmt::fmt)

# The coupled participant and its output file: the executable's, and tested without sockets.
add_library(mpsfem_structure_participant src/coupled_structure.cpp src/structure_output.cpp)
target_include_directories(mpsfem_structure_participant PUBLIC src)
target_link_libraries(mpsfem_structure_participant PUBLIC mpsfem_structure mpsfem_protocol PRIVATE fmt::fmt)

add_executable(mpsfem-structure src/main.cpp src/recorded_loads.cpp)
target_link_libraries(mpsfem-structure PRIVATE mpsfem_structure_participant CLI11::CLI11 fmt::fmt)

add_executable(test_structure_fem
  tests/test_static.cpp
  tests/test_modal.cpp
  tests/test_dynamics.cpp
  tests/test_large_deflection.cpp
  tests/test_case.cpp
  tests/test_added_mass.cpp
  tests/test_checkpoint.cpp)
target_link_libraries(test_structure_fem PRIVATE mpsfem_structure mpsfem_case GTest::gtest_main)
gtest_discover_tests(test_structure_fem TEST_PREFIX structure.)

# CoupledStructure driven call by call with constructed messages, as serve() drives it.
add_executable(test_structure_participant tests/test_coupled_structure.cpp)
target_link_libraries(test_structure_participant PRIVATE mpsfem_structure_participant mpsfem_test_support GTest::gtest_main)
gtest_discover_tests(test_structure_participant TEST_PREFIX structure.)

# Microseconds per step for 10 ... 1000 elements (`./mpsfem bench structure`).
add_executable(mpsfem-structure-bench src/bench.cpp)
target_link_libraries(mpsfem-structure-bench PRIVATE mpsfem_structure fmt::fmt)
