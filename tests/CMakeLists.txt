# Catch2 tests mirroring the folders: one binary per folder, each registered twice with ctest,
# once for the fast tests (label "fast") and once for the [slow] ones (label "slow").
find_package(Catch2 2.13 REQUIRED)

add_library(sssval_test_support STATIC
    support/catch_main.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/support/tolerances.cpp)
target_link_libraries(sssval_test_support PUBLIC Catch2::Catch2 sssval_core)
target_include_directories(sssval_test_support PUBLIC ${CMAKE_SOURCE_DIR})
file(GLOB SSSVAL_SUPPORT_EXTRA CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
list(FILTER SSSVAL_SUPPORT_EXTRA EXCLUDE REGEX "/(catch_main|tolerances)\\.cpp$")
target_sources(sssval_test_support PRIVATE ${SSSVAL_SUPPORT_EXTRA})

# sssval_add_test_folder(core sssval_core) -> binary tests_core from tests/core/*.cpp
function(sssval_add_test_folder folder)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
    if(NOT sources)
        return()
    endif()
    add_executable(tests_${folder} ${sources})
    target_link_libraries(tests_${folder} PRIVATE sssval_test_support ${ARGN})
    target_compile_definitions(tests_${folder} PRIVATE
        SSSVAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        SSSVAL_BINARY_DIR="${CMAKE_BINARY_DIR}"
        SSSVAL_CLI="${CMAKE_BINARY_DIR}/sssval")
    add_test(NAME ${folder}_fast COMMAND tests_${folder} "~[slow]" --order decl)
    set_tests_properties(${folder}_fast PROPERTIES LABELS fast)
    # Register the slow half only when the folder has [slow] tests: Catch2 fails on an empty match.
    set(has_slow FALSE)
    foreach(source IN LISTS sources)
        file(STRINGS ${source} slow_lines REGEX "\\[slow\\]")
        if(slow_lines)
            set(has_slow TRUE)
        endif()
    endforeach()
    if(has_slow)
        add_test(NAME ${folder}_slow COMMAND tests_${folder} "[slow]" --order decl)
        set_tests_properties(${folder}_slow PROPERTIES LABELS slow)
    endif()
endfunction()

sssval_add_test_folder(core sssval_core)
sssval_add_test_folder(diffusion sssval_diffusion sssval_external_models)
sssval_add_test_folder(mc sssval_mc sssval_diffusion)
sssval_add_test_folder(scene sssval_scene)
sssval_add_test_folder(render sssval_render)
sssval_add_test_folder(compare sssval_compare sssval_compare_image)
sssval_add_test_folder(cli sssval_cli)
sssval_add_test_folder(fuzz sssval_fuzz_targets)
# dist/ with or without MPI (SSSVAL_MPI): the one-process path of either build.
sssval_add_test_folder(dist sssval_dist)
if(TARGET tests_dist)
    target_compile_definitions(tests_dist PRIVATE SSSVAL_EXPECT_MPI=$<BOOL:${SSSVAL_MPI}>)
endif()
# The CLI tests drive the built binary: build it first so they never test a stale one.
if(TARGET sssval AND TARGET tests_cli)
    add_dependencies(tests_cli sssval)
endif()

# The Python module's pytest suite (tests/python, python/): it drives the module and, for the
# bitwise comparisons, the CLI (both part of the normal build).
if(TARGET sssval_python)
    add_test(NAME python_fast
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_fast PROPERTIES LABELS fast
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SSSVAL_CLI=${CMAKE_BINARY_DIR}/sssval;MPLBACKEND=Agg")
endif()

# scripts/speed_table.py (issue 28's speed table) without MCML or Blender: its table from canned
# rows, its bad-input lines, and a --quick run of the MCML rows against a fake MCML
# (tests/scripts; a few seconds).
if(Python_EXECUTABLE AND TARGET sssval)
    add_test(NAME speed_table_fast
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_speed_table.py)
    set_tests_properties(speed_table_fast PROPERTIES LABELS fast
        ENVIRONMENT "SSSVAL_BUILD=${CMAKE_BINARY_DIR}")
endif()

# Documentation references (scripts/check_doc_links.py): every docs/<name>.md#<anchor> in the sources
# and every relative link of README.md and docs/*.md resolves, and no citation of a reference
# outside the repository remains. Python_EXECUTABLE is set when the Python module is configured.
if(Python_EXECUTABLE)
    set(SSSVAL_DOCS_PYTHON ${Python_EXECUTABLE})
else()
    set(SSSVAL_DOCS_PYTHON python3)
endif()
add_test(NAME docs_fast
         COMMAND ${SSSVAL_DOCS_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/check_doc_links.py ${CMAKE_SOURCE_DIR})
set_tests_properties(docs_fast PROPERTIES LABELS fast)

# MPI (dist/): the built binary under `mpirun -np 2 --oversubscribe` (tests/mpi). CI runs as
# root, which OpenMPI refuses without the two variables below; skipped (77) without mpirun.
if(SSSVAL_MPI AND TARGET sssval)
    file(GLOB mpi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
    add_executable(tests_mpi ${mpi_sources})
    target_link_libraries(tests_mpi PRIVATE sssval_test_support sssval_render)
    set(mpiexec "${MPIEXEC_EXECUTABLE}")
    if(NOT mpiexec)
        set(mpiexec mpirun)
    endif()
    target_compile_definitions(tests_mpi PRIVATE SSSVAL_CLI="${CMAKE_BINARY_DIR}/sssval"
                               SSSVAL_MPIEXEC="${mpiexec}")
    add_dependencies(tests_mpi sssval)
    set(mpi_test_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    if(SSSVAL_SANITIZE)
        # OpenMPI leaks ~120 kB per process at exit from components it has already dlclose'd,
        # so LeakSanitizer can neither name nor suppress them: the ranks run without leak
        # checks (ASan and UBSan errors still fail them). Our own code's leaks are checked by
        # every other test folder, which runs the same code in one process.
        list(APPEND mpi_test_env
             "ASAN_OPTIONS=halt_on_error=1:detect_leaks=0:strict_string_checks=1")
    endif()
    foreach(half fast slow)
        if(half STREQUAL fast)
            set(filter "~[slow]")
        else()
            set(filter "[slow]")
        endif()
        add_test(NAME mpi_${half}
                 COMMAND sh -c "[ -x \"$1\" ] || exit 77; shift; exec \"$@\""
                         sh "${mpiexec}" $<TARGET_FILE:tests_mpi> "${filter}" --order decl)
        set_tests_properties(mpi_${half} PROPERTIES LABELS ${half} SKIP_RETURN_CODE 77
                             ENVIRONMENT "${mpi_test_env}")
    endforeach()
endif()

# Plugins that go wrong (tests/plugins/bad_plugin.cpp, one per kind of fault) for the CLI's
# bad-plugin tests: build/tests/plugins/libbad_plugin_<kind>.so.
foreach(kind ok abi no_entry nan negative throws status duplicate builtin_name)
    add_library(bad_plugin_${kind} MODULE plugins/bad_plugin.cpp)
    string(TOUPPER ${kind} upper)
    target_compile_definitions(bad_plugin_${kind} PRIVATE SSSVAL_BAD_PLUGIN_${upper})
    target_include_directories(bad_plugin_${kind} PRIVATE ${CMAKE_SOURCE_DIR}/include)
    set_target_properties(bad_plugin_${kind} PROPERTIES
                          LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/plugins)
    if(TARGET tests_cli)
        add_dependencies(tests_cli bad_plugin_${kind})
    endif()
endforeach()
if(TARGET tests_cli)
    add_dependencies(tests_cli sssval_dipole_plugin)
endif()

# The installed program (scripts/test_install.sh): install into a temporary prefix, run the
# installed binary from elsewhere (its data found beside it), and build the example plugin
# against the installed header alone.
if(TARGET sssval)
    add_test(NAME install_fast
             COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/test_install.sh ${CMAKE_BINARY_DIR}
                     ${CMAKE_C_COMPILER})
    set_tests_properties(install_fast PROPERTIES LABELS fast)
endif()

# The installed libraries, the pip-installed Python module and the Debian package
# (scripts/test_package.sh): not in the sanitizer build (an instrumented library does not link
# into an uninstrumented consumer, and that build has no Python module).
if(TARGET sssval AND TARGET sssval_python)
    add_test(NAME package_install
             COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/test_package.sh ${CMAKE_BINARY_DIR})
    set_tests_properties(package_install PROPERTIES LABELS package)
endif()

# report.html of compare, validate-render and validate-external (scripts/test_html_reports.sh):
# well-formed, self-contained, every link and image resolving; and, label browser, the pages in
# Debian's headless Chromium (skipped with 77 without it; .ci/run installs it as root).
if(TARGET sssval)
    add_test(NAME html_reports_fast
             COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/test_html_reports.sh ${CMAKE_BINARY_DIR})
    set_tests_properties(html_reports_fast PROPERTIES LABELS fast)
    add_test(NAME html_reports_browser
             COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/test_html_reports.sh ${CMAKE_BINARY_DIR}
                     browser)
    set_tests_properties(html_reports_browser PROPERTIES LABELS browser SKIP_RETURN_CODE 77
                         TIMEOUT 900)
endif()

# Blender's Cycles against the MC ground truth (tests/blender/test_cycles.py, issue 22): the
# built-in test scenes exported with `sssval export --to blender`, rendered by Debian's
# `blender` and checked with `sssval validate-external`. Label `blender`; skipped (77) without
# `blender` on PATH (.ci/run installs it when it runs as root).
if(TARGET sssval)
    add_test(NAME blender_cycles
             COMMAND ${SSSVAL_DOCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/blender/test_cycles.py
                     ${CMAKE_BINARY_DIR}/sssval ${CMAKE_SOURCE_DIR}
                     ${CMAKE_BINARY_DIR}/tests/blender_cycles)
    set_tests_properties(blender_cycles PROPERTIES LABELS blender SKIP_RETURN_CODE 77
                         TIMEOUT 1800)
endif()

# Formatting (scripts/check_format.sh): registered where clang-format is installed.
find_program(SSSVAL_CLANG_FORMAT clang-format)
if(SSSVAL_CLANG_FORMAT)
    add_test(NAME format_fast
             COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_format.sh ${SSSVAL_CLANG_FORMAT})
    set_tests_properties(format_fast PROPERTIES LABELS fast SKIP_RETURN_CODE 77)
endif()
