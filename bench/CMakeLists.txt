# Google Benchmark programs (`make bench`): speed goals live here, never in timed tests.
find_package(benchmark REQUIRED)
file(GLOB SSSVAL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS SSSVAL_BENCH_SOURCES)
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE sssval_compare benchmark::benchmark)
    if(name STREQUAL "bench_scene" OR name STREQUAL "study_curvature")
        target_link_libraries(${name} PRIVATE sssval_scene)  # meshes and Embree
    endif()
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
