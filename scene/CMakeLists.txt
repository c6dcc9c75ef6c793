# scene: the scene description (scene.h), its JSON reader and built-in scenes (scene_file.h),
# meshes (OBJ, procedural), their validation, the Embree scene and the mesh geometry for the MC
# kernel. The only target that links Embree (docs/design.md#layers). Depends on diffusion (the
# artist inversion of scene materials), mc and core.
find_package(embree 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
# Closing a scanned mesh's holes (hole_filling.h): CGAL, whose hole fairing solves with Eigen.
# (PLY and STL have our own readers: ply_loader.h says why not a library's.)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
file(GLOB SSSVAL_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sssval_scene STATIC ${SSSVAL_SCENE_SOURCES})
target_link_libraries(sssval_scene PUBLIC sssval_diffusion sssval_mc sssval_core
                      PRIVATE embree tinyobjloader::tinyobjloader_double
                              CGAL::CGAL Eigen3::Eigen)
# CGAL uses Eigen's sparse solvers only when told that Eigen is there.
set_source_files_properties(hole_filling.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
# Built-in scenes live in data/scenes/ of the source tree; the environment variable
# SSSVAL_DATA_DIR overrides this default at run time (scene_file.h).
target_compile_definitions(sssval_scene PRIVATE SSSVAL_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
