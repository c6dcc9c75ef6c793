# diffusion/external: models from outside the library (issue 20): profile tables and C plugins,
# registered by name in diffusion/'s registry. Depends on diffusion and core only; dlopen for
# the plugins.
file(GLOB SSSVAL_EXTERNAL_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sssval_external_models STATIC ${SSSVAL_EXTERNAL_MODEL_SOURCES})
target_link_libraries(sssval_external_models PUBLIC sssval_diffusion ${CMAKE_DL_LIBS})
target_include_directories(sssval_external_models PUBLIC ${CMAKE_SOURCE_DIR}/include)
