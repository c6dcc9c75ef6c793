# examples/plugin: the classical dipole as a C plugin (include/sssval/plugin.h), built with the
# project so that the tests can load it; build/examples/plugin/libsssval_dipole_plugin.so.
add_library(sssval_dipole_plugin MODULE plugin/dipole_plugin.c)
target_include_directories(sssval_dipole_plugin PRIVATE ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(sssval_dipole_plugin PRIVATE m)
set_target_properties(sssval_dipole_plugin PROPERTIES
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples/plugin)
