# diffusion: the analytic profiles, one model per file. Depends on core only.
file(GLOB SSSVAL_DIFFUSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sssval_diffusion STATIC ${SSSVAL_DIFFUSION_SOURCES})
target_link_libraries(sssval_diffusion PUBLIC sssval_core)
add_subdirectory(external)
