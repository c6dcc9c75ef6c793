# Fuzz targets (fuzz_target.h). The targets are an OBJECT library, so that their static
# registrars are always linked: into the corpus regression test (tests/fuzz, every build) and,
# with -DSSSVAL_FUZZ=ON under clang, into one libFuzzer binary per target (`make fuzz`).
file(GLOB SSSVAL_FUZZ_TARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/target_*.cpp)
set(SSSVAL_FUZZ_LIBS sssval_compare sssval_compare_image sssval_mc_run)

add_library(sssval_fuzz_targets OBJECT fuzz_target.cpp ${SSSVAL_FUZZ_TARGET_SOURCES})
target_link_libraries(sssval_fuzz_targets PUBLIC ${SSSVAL_FUZZ_LIBS})
target_include_directories(sssval_fuzz_targets PUBLIC ${CMAKE_SOURCE_DIR})

if(SSSVAL_FUZZ)
    add_custom_target(fuzz_targets)
    foreach(source ${SSSVAL_FUZZ_TARGET_SOURCES})
        get_filename_component(stem ${source} NAME_WE)
        string(REGEX REPLACE "^target_" "" name ${stem})
        add_executable(fuzz_${name} libfuzzer_main.cpp fuzz_target.cpp ${source})
        target_link_libraries(fuzz_${name} PRIVATE ${SSSVAL_FUZZ_LIBS})
        target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR})
        target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
        add_dependencies(fuzz_targets fuzz_${name})
    endforeach()
endif()
