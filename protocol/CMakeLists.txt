add_library(mpsfem_protocol src/value.cpp src/codec.cpp src/participant.cpp)
target_include_directories(mpsfem_protocol PUBLIC include)
target_link_libraries(mpsfem_protocol PUBLIC cppzmq PRIVATE msgpackc-cxx)
