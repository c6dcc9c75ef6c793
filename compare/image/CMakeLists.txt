# compare/image: rendered images against their ground truth (docs/rendering.md#4-error-maps): image
# metrics and error maps (image_diff), the diffusion render against the MC render
# (render_validation, with its render cache) and image gates. Uses the gates' spec, calibration,
# table and JUnit report from compare/.
file(GLOB SSSVAL_COMPARE_IMAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sssval_compare_image STATIC ${SSSVAL_COMPARE_IMAGE_SOURCES})
target_link_libraries(sssval_compare_image PUBLIC sssval_compare sssval_scene sssval_render)
