add_executable(fake-structure fakes/fake_structure.cpp)
target_link_libraries(fake-structure PRIVATE mpsfem_protocol mpsfem_case CLI11::CLI11)
