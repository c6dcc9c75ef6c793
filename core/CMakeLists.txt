# core: what mc/ and diffusion/ both need (optical parameters, Fresnel, special functions,
# quadrature) and the file contracts every reader and writer shares (atomic files, JSON inputs
# with line numbers).
file(GLOB SSSVAL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sssval_core STATIC ${SSSVAL_CORE_SOURCES})
target_include_directories(sssval_core PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(sssval_core PUBLIC PkgConfig::CERF nlohmann_json::nlohmann_json
                      Threads::Threads)
