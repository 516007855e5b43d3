# SPDX-License-Identifier: Apache-2.0
# One GoogleTest executable per tests/**/<unit>_test.cpp, mirroring include/, src/ and app/.
find_package(GTest REQUIRED)
include(GoogleTest)
if(NOT FUZZYLITE_INCLUDE_DIR OR NOT FUZZYLITE_LIBRARY)
  message(FATAL_ERROR "fuzzylite not found: install Debian's libfuzzylite-dev (make deps does)")
endif()

# Each test links the library it tests: tests/src/<lib>/ links amlfc::<lib>, tests/core/ and
# tests/link/ amlfc::core, tests/app/ (which run the binary) amlfc::core and nlohmann-json; the
# exceptions, by test name, are below (what the test includes).
set(AMLFC_TEST_LIBS_core_lqr_test amlfc::design)      # checks core's LQR against the design
set(AMLFC_TEST_LIBS_link_target_test amlfc::sim)      # the target side against the runner
set(AMLFC_TEST_LIBS_app_pil_cli_test amlfc::pil nlohmann_json::nlohmann_json) # a link client
set(AMLFC_TEST_LIBS_app_golden_test amlfc::pil nlohmann_json::nlohmann_json) # finds QEMU as pil does
set(AMLFC_TEST_LIBS_app_cli_test amlfc::fis nlohmann_json::nlohmann_json) # the CLI's U against fis's
set(AMLFC_TEST_LIBS_link_config_test amlfc::pil)      # the wire configuration of every scenario
set(AMLFC_TEST_LIBS_core_fuzzy_factored_test amlfc::fis) # the core's factored paths against the batch kernel
set(AMLFC_TEST_LIBS_firmware_pil_qemu_test amlfc::pil)
set(AMLFC_TEST_LIBS_firmware_vesc_standin_test amlfc::pil)
set(AMLFC_TEST_LIBS_src_fis_fis_oracle_test amlfc::fis amlfc::io)
set(AMLFC_TEST_LIBS_src_fisext_conformance_test amlfc::fisext amlfc::fis amlfc::io) # and our own importer
set(AMLFC_TEST_LIBS_src_sim_external_test amlfc::sim amlfc::fis amlfc::fisext) # fis: against our own engine
foreach(t src_sim_compare_test src_sim_compare_text_test src_sim_faults_test src_sim_metric_table_test src_sim_sweep_test) # they read sim's --json
  set(AMLFC_TEST_LIBS_${t} amlfc::sim nlohmann_json::nlohmann_json)
endforeach()

file(GLOB_RECURSE AMLFC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${AMLFC_TEST_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  string(REGEX REPLACE "\\.cpp$" "" name ${rel})
  string(REPLACE "/" "_" name ${name})
  if(DEFINED AMLFC_TEST_LIBS_${name})
    set(libs ${AMLFC_TEST_LIBS_${name}})
  elseif(rel MATCHES "^src/([a-z]+)/")
    set(libs amlfc::${CMAKE_MATCH_1})
  elseif(rel MATCHES "^(core|link)/")
    set(libs amlfc::core)
  else()
    set(libs amlfc::core nlohmann_json::nlohmann_json) # tests/app/: the binary, its --json
  endif()
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${FUZZYLITE_INCLUDE_DIR})
  target_link_libraries(${name} PRIVATE ${libs} GTest::gtest_main ${FUZZYLITE_LIBRARY})
  target_compile_options(${name} PRIVATE ${AMLFC_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    AMLFC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    AMLFC_BINARY="$<TARGET_FILE:amlfc>"
    AMLFC_FIRMWARE_IMAGE="${AMLFC_FIRMWARE_IMAGE}")
  add_dependencies(${name} amlfc)
  if(TARGET firmware)
    add_dependencies(${name} firmware) # tests/firmware/ runs the image in QEMU
  endif()
  if(TARGET vesc_standin AND rel MATCHES "^firmware/")
    add_dependencies(${name} vesc_standin) # and the VESC package in its stand-in
    target_compile_definitions(${name} PRIVATE AMLFC_VESC_STANDIN_IMAGE="${AMLFC_VESC_STANDIN_IMAGE}")
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endforeach()

# On a machine whose C math library rounds otherwise, the golden byte checks stand down instead of
# failing: glibc's code for a CPU without FMA, chosen by its tunable, is such a library
# (tests/app/math_fingerprint.hpp). Where the CPU has no FMA the checks stand down anyway.
add_test(NAME app_golden_test.StandsDownOnAMathLibraryThatRoundsOtherwise
  COMMAND app_golden_test --gtest_filter=Cli.FaultInjectionGivesTheGoldenBytes)
set_tests_properties(app_golden_test.StandsDownOnAMathLibraryThatRoundsOtherwise PROPERTIES
  ENVIRONMENT "GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA" PASS_REGULAR_EXPRESSION "\\[  SKIPPED \\] 1 test")

# The core headers compile for the Cortex-M4F target, freestanding (docs/FIRMWARE.md).
find_program(ARM_GXX arm-none-eabi-g++)
if(ARM_GXX)
  add_test(NAME core_compiles_for_cortex_m4f
    COMMAND ${ARM_GXX} -std=c++20 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
            -fno-exceptions -fno-rtti -fno-threadsafe-statics -Wall -Wextra -Wdouble-promotion
            -Wfloat-conversion -Werror -O2 -I${PROJECT_SOURCE_DIR}/include
            -c ${CMAKE_CURRENT_SOURCE_DIR}/target/core_target.cpp -o ${CMAKE_CURRENT_BINARY_DIR}/core_target.o)
else()
  message(WARNING "arm-none-eabi-g++ not found: the target compile test is not registered (make deps installs it)")
endif()

# The HTML report in a real browser (tests/browser): `amlfc report` writes the whole page (five
# scenarios x six controllers and the rider sweep), then Debian's headless Chromium, driven by
# playwright-core, checks it and leaves report.png here. Skipped (exit 77) with the reason when
# node, tests/browser/node_modules or /usr/bin/chromium is missing; `make test` installs them.
add_test(NAME report_page_written COMMAND amlfc report --out ${CMAKE_CURRENT_BINARY_DIR}/report.html)
set_tests_properties(report_page_written PROPERTIES FIXTURES_SETUP report_page TIMEOUT 1200)
add_test(NAME report_page_in_chromium
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh ${CMAKE_CURRENT_BINARY_DIR}/report.html
          ${CMAKE_CURRENT_BINARY_DIR}/report.png)
set_tests_properties(report_page_in_chromium PROPERTIES FIXTURES_REQUIRED report_page SKIP_RETURN_CODE 77
                     TIMEOUT 600)

# No file under src/, include/ or app/ over 450 lines (docs/ARCHITECTURE.md); the second test
# holds the check to a file one line too long, so that a check that passes everything fails.
option(AMLFC_CHECK_FILE_SIZE "Test that no file under src/, include/ or app/ has more than 450 lines" ON)
if(AMLFC_CHECK_FILE_SIZE)
  add_test(NAME source_files_fit_in_one_sitting
    COMMAND ${CMAKE_COMMAND} "-DROOTS=${PROJECT_SOURCE_DIR}/src|${PROJECT_SOURCE_DIR}/include|${PROJECT_SOURCE_DIR}/app"
            -DBASE=${PROJECT_SOURCE_DIR} -DMAX_LINES=450 -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_file_size.cmake)
  set(long_dir ${CMAKE_CURRENT_BINARY_DIR}/layers/file_size)
  file(MAKE_DIRECTORY ${long_dir})
  string(REPEAT "x\n" 451 long_text)
  file(WRITE ${long_dir}/long.cpp "${long_text}")
  file(WRITE ${long_dir}/short.cpp "x\n")
  add_test(NAME source_files_fit_in_one_sitting_refuses_451_lines
    COMMAND ${CMAKE_COMMAND} -DROOTS=${long_dir} -DBASE=${long_dir} -DMAX_LINES=450
            -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_file_size.cmake)
  set_tests_properties(source_files_fit_in_one_sitting_refuses_451_lines PROPERTIES
    PASS_REGULAR_EXPRESSION "long.cpp: 451 lines" FAIL_REGULAR_EXPRESSION "short.cpp")
endif()

# The layering (docs/BUILDING.md): a library sees its own directory and those of what it links,
# nothing else of src/. layers_<lib>_cannot_include_<dir> compiles #include "<dir>/x.hpp" with
# exactly what a source of <lib> sees and passes only if that fails for want of the header;
# layers_<lib>_sees_<dir> checks the same command compiles what <lib> may include.
function(amlfc_layer_check lib header expect test)
  set(prop INCLUDE_DIRECTORIES) # with those of what lib links
  if(lib STREQUAL "core")
    set(prop INTERFACE_INCLUDE_DIRECTORIES) # header-only: what its users see
  endif()
  add_test(NAME ${test}
    COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DHEADER=${header} -DEXPECT=${expect}
            "-DINCLUDES=$<JOIN:$<TARGET_PROPERTY:amlfc_${lib},${prop}>,|>"
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/layers/${test} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_include.cmake)
endfunction()
amlfc_layer_check(model sim/runner.hpp fail layers_model_cannot_include_sim)
amlfc_layer_check(model design/lqr_design.hpp fail layers_model_cannot_include_design)
amlfc_layer_check(model model/plant.hpp pass layers_model_sees_model)
amlfc_layer_check(design sim/scenario.hpp fail layers_design_cannot_include_sim)
amlfc_layer_check(sim tune/tune.hpp fail layers_sim_cannot_include_tune)
amlfc_layer_check(sim pil/pil.hpp fail layers_sim_cannot_include_pil)
amlfc_layer_check(sim sim/runner.hpp pass layers_sim_sees_sim)
amlfc_layer_check(log log/fit.hpp pass layers_log_sees_log)
amlfc_layer_check(log sim/runner.hpp pass layers_log_sees_sim)
amlfc_layer_check(log report/report.hpp fail layers_log_cannot_include_report)
amlfc_layer_check(sim log/fit.hpp fail layers_sim_cannot_include_log)
amlfc_layer_check(fis model/plant.hpp fail layers_fis_cannot_include_model)
amlfc_layer_check(core io/io.hpp fail layers_core_cannot_include_io)
amlfc_layer_check(core model/plant.hpp fail layers_core_cannot_include_model)
amlfc_layer_check(core sim/runner.hpp fail layers_core_cannot_include_sim)
amlfc_layer_check(core amlfc/link/target.hpp pass layers_core_sees_core)

# The package (docs/BUILDING.md): tests/package/consumer built against an installed tree
# (find_package) and against the source tree (add_subdirectory), checked against the binary.
foreach(mode installed subdirectory)
  add_test(NAME package_consumer_${mode}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package/${mode} -DCXX=${CMAKE_CXX_COMPILER}
            -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DAMLFC=$<TARGET_FILE:amlfc>
            "-DFLAGS=${CMAKE_CXX_FLAGS}" "-DLDFLAGS=${CMAKE_EXE_LINKER_FLAGS}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
  set_tests_properties(package_consumer_${mode} PROPERTIES TIMEOUT 1800 PROCESSORS 2) # builds with -j 2
endforeach()
# Building the whole tree again as a subdirectory takes about 4 minutes of both cores: it runs in
# `make test-slow`, a step of CI of its own, so that `make test` stays within its 20 minutes.
set_tests_properties(package_consumer_subdirectory PROPERTIES LABELS slow)

# The README's cluster recipes, read from README.md (tests/cluster): a one-node Slurm of the test's
# own (root only) and GNU parallel, each with a shard cancelled and resumed, the merge compared with
# one process. Skipped (exit 77) with the reason when they cannot run here.
foreach(recipe slurm parallel)
  add_test(NAME cluster_${recipe}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cluster/${recipe}_test.sh $<TARGET_FILE:amlfc> ${PROJECT_SOURCE_DIR}/README.md)
  set_tests_properties(cluster_${recipe} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()

# The Python module (tests/python, pytest): one ctest per file, with the module of build/python
# and the binary it is compared with. Not registered without the module: an ASan build leaves it
# out (CMakeLists.txt), and so does -DAMLFC_BUILD_PYTHON=OFF. No cache or bytecode is written
# into the source tree.
if(TARGET amlfc_python)
  file(GLOB AMLFC_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t ${AMLFC_PYTHON_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${AMLFC_PYTHON} -m pytest -q -p no:cacheprovider --rootdir=${CMAKE_CURRENT_SOURCE_DIR}/python ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;AMLFC_BINARY=$<TARGET_FILE:amlfc>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

# The layout (CONTRIBUTING.md): every tracked .hpp and .cpp as clang-format lays it out with
# .clang-format; tests/tools/check_format.sh lists the files that are not. clang-format 14 is the
# one the layout is checked with: another version lays some constructs out otherwise.
find_program(AMLFC_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(AMLFC_CLANG_FORMAT)
  add_test(NAME sources_are_clang_formatted
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_format.sh ${PROJECT_SOURCE_DIR} ${AMLFC_CLANG_FORMAT})
else()
  message(WARNING "clang-format not found: the format check is not registered (make deps installs it)")
endif()
