# SPDX-License-Identifier: Apache-2.0
# The Cortex-M4F image for QEMU's mps2-an386 (docs/FIRMWARE.md). Configure with the toolchain file:
#   cmake -S firmware -B build/firmware -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/arm-none-eabi.cmake
# The host build (../CMakeLists.txt) does this itself when arm-none-eabi-g++ is installed.
cmake_minimum_required(VERSION 3.25)
project(amlfc_firmware LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2: the control step's speed for its size; -O3 or -O2 -fpeel-loops unroll every loop for 10-25 KB
# more, -Os alone costs a third more instructions per AMLFC step (docs/PERFORMANCE.md has the table).
set(AMLFC_FW_OPT "-O2" CACHE STRING "Optimisation of the image")
set(CMAKE_CXX_FLAGS_RELEASE "${AMLFC_FW_OPT}")

# The control code's run-once part (control_setup.cpp: configuration, the parameter checks, the
# parameter fault) and the safety supervisor's step, for size. The step (control.cpp: every
# controller's step, AFSMC's included, which the 5,000-instruction budget needs) keeps AMLFC_FW_OPT.
set(AMLFC_FW_SETUP_OPT "-Os" CACHE STRING "Optimisation of firmware/src/control_setup.cpp")

set(LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
add_executable(amlfc_fw src/startup.cpp src/board.cpp src/control.cpp src/control_setup.cpp src/main.cpp)
separate_arguments(AMLFC_FW_SETUP_OPT_LIST UNIX_COMMAND "${AMLFC_FW_SETUP_OPT}")
set_source_files_properties(src/control_setup.cpp PROPERTIES COMPILE_OPTIONS "${AMLFC_FW_SETUP_OPT_LIST}")
set_target_properties(amlfc_fw PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${LINKER_SCRIPT})
target_include_directories(amlfc_fw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../include)
# AMLFC_UNROLL_LOOPS: the core's few marked hot loops of 5 (fuzzy_system.hpp) unrolled, which
# -O2 does not do; measured, the AMLFC step is 310 instructions shorter for 436 bytes, where
# -fpeel-loops unrolls every loop for 10 KB.
target_compile_definitions(amlfc_fw PRIVATE AMLFC_UNROLL_LOOPS)
# AMLFC_WITHOUT_PAPER_LITERAL: Algorithms 4-5 as printed (the paper_literal mode, a reproduction
# of the paper's text; docs/CONTROLLER.md) stay on the host: 1 KB of flash. A config that asks
# for it is refused (bad_config).
target_compile_definitions(amlfc_fw PRIVATE AMLFC_WITHOUT_PAPER_LITERAL)
# AMLFC_CAPPED_RATE_ONLY: the learning-rate rules other than the default capped one (the
# plant-gain estimate's least squares; docs/CONTROLLER.md) stay on the host, like paper_literal.
target_compile_definitions(amlfc_fw PRIVATE AMLFC_CAPPED_RATE_ONLY)
# AMLFC's robust adaptive law (core/robust_law.hpp) is compiled: the link carries the law and its
# options (ConfigMsg), and the image runs whichever the configuration asks for.
# AMLFC_WITHOUT_SLOPE_BOUND: but not its slope bound (slope_max > 0 is refused, bad_config, and
# `amlfc pil` refuses it before a run). Its second inference a step, at the origin, measured on
# balance with slope_max = 3: 7,155 instructions a whole step (max), past the 5,000 of the budget;
# the robust law without it is 4,819.
target_compile_definitions(amlfc_fw PRIVATE AMLFC_WITHOUT_SLOPE_BOUND)
# The core's freestanding rules (docs/ARCHITECTURE.md), and -ffp-contract=off: GCC would otherwise fuse
# a*b+c into the FPU's VFMA, which rounds once where the host (x86-64 without FMA) rounds twice,
# and the float results of target and host would part for no reason but that.
target_compile_options(amlfc_fw PRIVATE
  -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -fno-math-errno
  -ffp-contract=off -ffunction-sections -fdata-sections
  -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion -Wfloat-conversion -Werror)
# Own startup (no crt0), newlib's libm for expf, libc only for what GCC may call (memcpy,
# memset); no heap and no system calls (nothing provides _sbrk or _write).
# expf and logf go straight to newlib's fdlibm kernels: its wrappers (wf_exp.c, wf_log.c) only
# test _LIB_VERSION and finitef and set errno, which -fno-math-errno says nobody reads. The
# kernels return the same values (0 and inf at the under- and overflow thresholds as well), and
# cost 12 instructions a call less; errno's 96-byte reentrancy struct goes with them.
target_link_options(amlfc_fw PRIVATE
  -T ${LINKER_SCRIPT} -nostartfiles -nostdlib -Wl,--gc-sections -Wl,-Map=$<TARGET_FILE_DIR:amlfc_fw>/amlfc_fw.map
  -Wl,--no-warn-rwx-segments -Wl,--defsym=expf=__ieee754_expf -Wl,--defsym=logf=__ieee754_logf)
target_link_libraries(amlfc_fw PRIVATE -Wl,--start-group m c_nano gcc -Wl,--end-group)

if(AMLFC_ARM_SIZE)
  add_custom_command(TARGET amlfc_fw POST_BUILD COMMAND ${AMLFC_ARM_SIZE} $<TARGET_FILE:amlfc_fw>)
endif()
