# python: the `sssval` Python module (issue 12), thin pybind11 bindings over the libraries.
file(GLOB SSSVAL_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(sssval_python ${SSSVAL_PYTHON_SOURCES})
target_link_libraries(sssval_python PRIVATE sssval_resolve sssval_compare sssval_compare_image sssval_external_models)
# `import sssval` finds build/python/sssval.cpython-*.so.
set_target_properties(sssval_python PROPERTIES OUTPUT_NAME sssval
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# `cmake --install`: into P/lib/python3/dist-packages, the directory Debian's python3 reads for
# the prefix /usr (the .deb); for another prefix, `pip install .` (pyproject.toml) or PYTHONPATH.
set(SSSVAL_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the Python module, relative to the prefix")
install(TARGETS sssval_python LIBRARY DESTINATION ${SSSVAL_PYTHON_INSTALL_DIR})
