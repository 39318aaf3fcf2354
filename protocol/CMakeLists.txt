add_library(mpsfem_protocol src/value.cpp src/codec.cpp src/participant.cpp src/hub.cpp src/h5_series.cpp)
target_include_directories(mpsfem_protocol PUBLIC include)
target_link_libraries(mpsfem_protocol PUBLIC cppzmq PRIVATE msgpackc-cxx hdf5_c)

set(vectors_dir "${CMAKE_CURRENT_SOURCE_DIR}/vectors")

add_executable(test_protocol tests/test_vectors.cpp tests/test_h5_series.cpp)
target_link_libraries(test_protocol PRIVATE mpsfem_protocol hdf5_c GTest::gtest_main)
target_compile_definitions(test_protocol PRIVATE MPSFEM_VECTORS_DIR="${vectors_dir}")
gtest_discover_tests(test_protocol)

# The decoder under AddressSanitizer and UndefinedBehaviorSanitizer, built from its own sources.
add_executable(fuzz_decoder tests/fuzz_decoder.cpp src/codec.cpp src/value.cpp)
target_include_directories(fuzz_decoder PRIVATE include)
target_link_libraries(fuzz_decoder PRIVATE msgpackc-cxx)
target_compile_definitions(fuzz_decoder PRIVATE MPSFEM_VECTORS_DIR="${vectors_dir}")
target_compile_options(fuzz_decoder PRIVATE -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(fuzz_decoder PRIVATE -fsanitize=address,undefined)
add_test(NAME fuzz_decoder_short COMMAND fuzz_decoder 20000)
set_tests_properties(fuzz_decoder_short PROPERTIES TIMEOUT 300)

add_executable(bench_round_trip tests/bench_round_trip.cpp)
target_link_libraries(bench_round_trip PRIVATE mpsfem_protocol)
