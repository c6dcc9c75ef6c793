# scene: meshes (OBJ, procedural), their validation, the Embree scene and the mesh geometry for
# the MC kernel. The only target that links Embree (DESIGN.md, dependencies).
find_package(embree 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
file(GLOB SSSVAL_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sssval_scene STATIC ${SSSVAL_SCENE_SOURCES})
target_link_libraries(sssval_scene PUBLIC sssval_mc PRIVATE embree
                      tinyobjloader::tinyobjloader_double)
