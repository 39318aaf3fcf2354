# What the C++ tests of every module share (a scratch folder of their own).
add_library(mpsfem_test_support INTERFACE)
target_include_directories(mpsfem_test_support INTERFACE support/include)

add_executable(fake-structure fakes/fake_structure.cpp)
target_link_libraries(fake-structure PRIVATE mpsfem_protocol mpsfem_case CLI11::CLI11)
