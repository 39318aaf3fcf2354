add_library(mpsfem_case reader/src/case_file.cpp)
target_include_directories(mpsfem_case PUBLIC reader/include)
target_link_libraries(mpsfem_case PRIVATE tomlplusplus::tomlplusplus)

add_executable(test_case_file reader/tests/test_case_file.cpp)
target_link_libraries(test_case_file PRIVATE mpsfem_case GTest::gtest_main)
gtest_discover_tests(test_case_file)
