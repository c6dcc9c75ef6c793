# render: images with AOV layers, EXR and PNG files, environment maps, the renderers. The only
# folder that links OpenEXR and libpng.
find_package(OpenEXR 3 REQUIRED)
find_package(PNG REQUIRED)
file(GLOB SSSVAL_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sssval_render STATIC ${SSSVAL_RENDER_SOURCES})
# OpenEXRCore: the header-only pre-check of ReadExr (exr_io.cpp) before any pixel is allocated.
target_link_libraries(sssval_render PUBLIC sssval_scene
                      PRIVATE OpenEXR::OpenEXR OpenEXR::OpenEXRCore PNG::PNG)
