# A consumer of an installed sssval: cmake -S examples/consumer -B B -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.16)
project(sssval_consumer LANGUAGES CXX)
find_package(sssval 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_compile_features(consumer PRIVATE cxx_std_20)
target_link_libraries(consumer PRIVATE sssval::diffusion)
