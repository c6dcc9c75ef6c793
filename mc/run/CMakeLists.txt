# mc/run: configuration files, the run loop, result files and the result cache of `sssval mc`.
# Depends on mc and core only.
file(GLOB SSSVAL_MC_RUN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sssval_mc_run STATIC ${SSSVAL_MC_RUN_SOURCES})
target_link_libraries(sssval_mc_run PUBLIC sssval_mc sssval_core nlohmann_json::nlohmann_json)
