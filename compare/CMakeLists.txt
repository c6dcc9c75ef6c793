# compare: metrics, pairings, reports, plots, gates, sweeps, speed against error. The only
# folder below the CLI that sees both the MC and the diffusion models. Images against their
# ground truth (image metrics, error maps, render validation and its cache, image gates) are
# in compare/image, which builds on the gates here.
file(GLOB SSSVAL_COMPARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sssval_compare STATIC ${SSSVAL_COMPARE_SOURCES})
target_link_libraries(sssval_compare PUBLIC sssval_diffusion sssval_external_models sssval_mc_run sssval_render nlohmann_json::nlohmann_json)
# report.html (html_report.h): Markdown through Debian's cmark-gfm and its table extension.
pkg_check_modules(CMARK_GFM REQUIRED IMPORTED_TARGET libcmark-gfm)
find_library(CMARK_GFM_EXTENSIONS_LIBRARY cmark-gfm-extensions REQUIRED)
target_link_libraries(sssval_compare PRIVATE PkgConfig::CMARK_GFM ${CMARK_GFM_EXTENSIONS_LIBRARY})
add_subdirectory(image)
