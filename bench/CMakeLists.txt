# Google Benchmark programs (`make bench`): speed goals live here, never in timed tests.
find_package(benchmark REQUIRED)
file(GLOB SSSVAL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS SSSVAL_BENCH_SOURCES)
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    if(name STREQUAL "study_reference_total" OR name STREQUAL "study_qd_count")
        # table generators (issue 13): the MC and the models only, no benchmark library
        target_link_libraries(${name} PRIVATE sssval_mc sssval_diffusion)
        set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
        continue()
    endif()
    target_link_libraries(${name} PRIVATE sssval_compare benchmark::benchmark)
    if(name STREQUAL "bench_scene" OR name STREQUAL "study_curvature")
        target_link_libraries(${name} PRIVATE sssval_scene)  # meshes and Embree
    endif()
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
if(SSSVAL_BUILD_TESTS)
    # The SIMD-lanes study's kernel must stay bitwise equal to the scalar one (docs/guide/speed.md).
    add_test(NAME bench_lanes_fast COMMAND study_photon_lanes --benchmark_filter=Lanes
                                           --benchmark_min_time=0.01)
    set_tests_properties(bench_lanes_fast PROPERTIES LABELS fast SKIP_RETURN_CODE 77)
endif()
