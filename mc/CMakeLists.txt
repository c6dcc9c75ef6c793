# mc: Monte Carlo transport ground truth. Depends on core only (never on diffusion or compare).
file(GLOB SSSVAL_MC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SSSVAL_MC_SOURCES)
    add_library(sssval_mc STATIC ${SSSVAL_MC_SOURCES})
else()
    add_library(sssval_mc INTERFACE)
endif()
if(SSSVAL_MC_SOURCES)
    target_include_directories(sssval_mc PUBLIC $<BUILD_INTERFACE:${RANDOM123_INCLUDE_DIR}>)
    # The transport kernel never reads errno: without math-errno, sqrt becomes one instruction
    # and log a pure function. Values are unchanged (IEEE results do not depend on errno).
    target_compile_options(sssval_mc PRIVATE -fno-math-errno)
    target_link_libraries(sssval_mc PUBLIC sssval_core nlohmann_json::nlohmann_json Threads::Threads)
else()
    target_link_libraries(sssval_mc INTERFACE sssval_core)
endif()

# mc/run: the run layer over the kernel (configuration files, the run loop with stop rules,
# progress, checkpoints and signals, output writers and readers, the result cache).
add_subdirectory(run)
