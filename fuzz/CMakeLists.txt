# libFuzzer harnesses (clang only; Debian's clang ships libFuzzer). Configure with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DAMLFC_BUILD_TESTS=OFF -DAMLFC_BUILD_FUZZ=ON
# `make fuzz` does that, runs each harness for a bounded time on fuzz/corpus/<harness>/, and keeps
# what it finds in build-fuzz/.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AMLFC_BUILD_FUZZ needs clang for libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# Every finding aborts (no recovery), so libFuzzer keeps the input that caused it.
set(AMLFC_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

# The host library is instrumented as well: the parsers under test live there, and libFuzzer needs
# their coverage. The command line links it too, so it gets the runtimes.
target_compile_options(amlfc_host PUBLIC -fsanitize=fuzzer-no-link ${AMLFC_FUZZ_SANITIZERS})
target_link_options(amlfc_host INTERFACE ${AMLFC_FUZZ_SANITIZERS})

set(AMLFC_FUZZERS fis scenario controller)
foreach(name ${AMLFC_FUZZERS})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer ${AMLFC_FUZZ_SANITIZERS} ${AMLFC_WARNINGS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer ${AMLFC_FUZZ_SANITIZERS})
endforeach()
target_link_libraries(fis_fuzz PRIVATE amlfc_host)
target_link_libraries(scenario_fuzz PRIVATE amlfc_host)
target_link_libraries(controller_fuzz PRIVATE amlfc_core) # the core alone: no host code to link

list(TRANSFORM AMLFC_FUZZERS APPEND _fuzz OUTPUT_VARIABLE AMLFC_FUZZ_TARGETS)
add_custom_target(fuzzers DEPENDS ${AMLFC_FUZZ_TARGETS})
