cmake_minimum_required(VERSION 3.25)
project(sssval VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the reference path is double precision and never uses fast-math.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SSSVAL_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(SSSVAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SSSVAL_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SSSVAL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SSSVAL_FUZZ "Build the libFuzzer targets (clang only; `make fuzz`)" OFF)
option(SSSVAL_BUILD_PYTHON "Build the Python module (python/) when pybind11 is found" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(SSSVAL_WERROR)
    # GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O2
    # (GCC bug 105329); keep the warning visible but do not fail the build on it.
    add_compile_options(-Werror -Wno-error=restrict)
endif()
# Exact IEEE semantics on the reference path: forbid contraction across statements too.
add_compile_options(-fno-fast-math -ffp-contract=off)
if(SSSVAL_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
    # GCC 12 reports false -Wmaybe-uninitialized inside libstdc++'s std::function and std::regex
    # when instrumented (Catch2's main): keep the warning, do not fail the sanitizer build on it.
    add_compile_options(-Wno-error=maybe-uninitialized)
    # -O1 (after the build type's -O3, so it wins), as the ASan documentation advises: it
    # halves the instrumented build's compile time (cli/mc.cpp 37.7 s -> 22.0 s), which is most
    # of `make test-sanitize` in CI, and keeps the reports' stacks readable.
    add_compile_options(-O1)
endif()

if(SSSVAL_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "SSSVAL_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
    endif()
    # Coverage for libFuzzer in every library; the fuzz_* programs add the fuzzer runtime.
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(CERF REQUIRED IMPORTED_TARGET libcerf)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
find_package(Threads REQUIRED)
# MPI (dist/): `mpirun -np N sssval ...` spreads runs over processes, bitwise the one-process
# result. On by default when an MPI C++ library is found; off, every binary is one process.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
    set(sssval_mpi_default ON)
else()
    set(sssval_mpi_default OFF)
endif()
option(SSSVAL_MPI "Build with MPI (dist/): runs spread over mpirun's processes" ${sssval_mpi_default})
if(SSSVAL_MPI AND NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "SSSVAL_MPI=ON but no MPI C++ library found (libopenmpi-dev)")
endif()

# The Python module (python/, issue 12) links the static libraries into a shared object, so they
# are built position-independent whenever it is built. Not in the sanitizer or fuzz builds (an
# instrumented module would need the sanitizer runtime preloaded into python3). The Debian
# interpreter is preferred: its python3-numpy and python3-pytest are the ones the tests need.
if(SSSVAL_BUILD_PYTHON AND NOT SSSVAL_SANITIZE AND NOT SSSVAL_FUZZ)
    if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
        set(Python_EXECUTABLE /usr/bin/python3)
    endif()
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
    if(pybind11_FOUND)
        set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    else()
        message(STATUS "pybind11 not found: the Python module is not built")
    endif()
endif()

# Version and git revision for provenance headers in every output file.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE SSSVAL_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR NOT SSSVAL_GIT_REVISION)
    set(SSSVAL_GIT_REVISION "unknown")
endif()
# .git/HEAD names the branch; logs/HEAD changes with every commit and checkout: either re-runs
# this configuration so that the revision in the binaries is never stale.
foreach(git_file ${CMAKE_SOURCE_DIR}/.git/HEAD ${CMAKE_SOURCE_DIR}/.git/logs/HEAD)
    if(EXISTS ${git_file})
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${git_file})
    endif()
endforeach()
configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/sssval/version.h @ONLY)

# One library per folder; dependencies flow one way:
# core <- {diffusion, mc <- mc/run} <- compare <- cli.
add_subdirectory(core)
add_subdirectory(diffusion)
add_subdirectory(resolve)
add_subdirectory(mc)
add_subdirectory(scene)
add_subdirectory(render)
add_subdirectory(compare)
add_subdirectory(dist)
add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(examples)
if(pybind11_FOUND)
    add_subdirectory(python)
endif()

# `cmake --install build --prefix P` (issue 20: the plugin header is installed with the
# program): P/bin/sssval, which finds its data in P/share/sssval (scene/scene_file.h
# DataDirectory), P/include/sssval/plugin.h and the example plugin's source.
include(GNUInstallDirs)
install(TARGETS sssval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/sssval/plugin.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sssval)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sssval)
install(FILES examples/plugin/dipole_plugin.c
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sssval/examples/plugin)

# The libraries a C++ program builds on (issue 25): sssval::core, sssval::diffusion and
# sssval::mc through `find_package(sssval CONFIG)` (P/lib/cmake/sssval) or pkg-config's
# `sssval`; their headers under P/include/sssval/{core,diffusion,mc}/, included as the
# sources include them ("diffusion/profile.h"). examples/consumer/ is such a program.
set(SSSVAL_EXPORTED_LIBRARIES sssval_core sssval_diffusion sssval_mc)
foreach(library ${SSSVAL_EXPORTED_LIBRARIES})
    string(REPLACE "sssval_" "" export_name ${library})
    set_target_properties(${library} PROPERTIES EXPORT_NAME ${export_name})
    install(DIRECTORY ${export_name}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sssval/${export_name}
            FILES_MATCHING PATTERN "*.h" PATTERN "run" EXCLUDE PATTERN "external" EXCLUDE)
endforeach()
install(TARGETS ${SSSVAL_EXPORTED_LIBRARIES} EXPORT sssvalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sssval)
set(SSSVAL_CMAKE_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sssval)
install(EXPORT sssvalTargets NAMESPACE sssval:: DESTINATION ${SSSVAL_CMAKE_PACKAGE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/sssvalConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/package/sssvalConfig.cmake
                              INSTALL_DESTINATION ${SSSVAL_CMAKE_PACKAGE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/sssvalConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/sssvalConfig.cmake
              ${CMAKE_BINARY_DIR}/package/sssvalConfigVersion.cmake
        DESTINATION ${SSSVAL_CMAKE_PACKAGE_DIR})
file(RELATIVE_PATH SSSVAL_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(cmake/sssval.pc.in ${CMAKE_BINARY_DIR}/package/sssval.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/package/sssval.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# `cpack -G DEB` in the build directory (`make package`): a Debian package of everything above
# under /usr, its run-time dependencies found by dpkg-shlibdeps from the binaries themselves.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME sssval)
set(CPACK_PACKAGE_VENDOR "the sssval developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "reference physics validator for subsurface scattering (MC ground truth, diffusion profiles)")
set(CPACK_PACKAGE_CONTACT "the sssval developers <sssval@invalid>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The Python module needs NumPy at run time; the headers and static libraries need the -dev
# packages of what they include and link (a C++ consumer's build, not the program's run).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libcerf-dev, nlohmann-json3-dev, librandom123-dev, pkg-config")
include(CPack)

if(SSSVAL_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(SSSVAL_BUILD_BENCH)
    add_subdirectory(bench)
endif()
