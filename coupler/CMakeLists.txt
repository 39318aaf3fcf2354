add_library(mpsfem_coupling src/particle_groups.cpp src/extrapolation.cpp src/hello_parsing.cpp src/settings.cpp
            src/recorder.cpp src/coupling_schedule.cpp src/acceleration.cpp src/window_iteration.cpp
            src/added_mass_relaxation.cpp)
target_include_directories(mpsfem_coupling PUBLIC src)
target_link_libraries(mpsfem_coupling PUBLIC mpsfem_protocol mpsfem_case Eigen3::Eigen PRIVATE fmt::fmt)

add_executable(mpsfem-coupler src/main.cpp)
target_link_libraries(mpsfem-coupler PRIVATE mpsfem_coupling CLI11::CLI11)

add_executable(test_coupler tests/test_particle_groups.cpp tests/test_extrapolation.cpp tests/test_acceleration.cpp
               tests/test_added_mass_relaxation.cpp
               tests/test_window_iteration.cpp)
target_link_libraries(test_coupler PRIVATE mpsfem_coupling GTest::gtest_main)
gtest_discover_tests(test_coupler)
