# SPDX-License-Identifier: Apache-2.0
# The VESC firmware's stand-in for QEMU's netduinoplus2 (docs/FIRMWARE.md, "The VESC package"),
# with the package (../../vesc) built for it: the same sources, the function table in SRAM
# (AMLFC_VESC_TABLE_ADDR) because QEMU 7.2 has no CCM. Configure with the firmware's toolchain file.
cmake_minimum_required(VERSION 3.25)
project(amlfc_vesc_standin LANGUAGES CXX ASM)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(AMLFC_VESC_TABLE_ADDR "0x2001F800u" CACHE STRING "The function table: SRAM's last 2 KB (netduinoplus2.ld)")
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../vesc ${CMAKE_CURRENT_BINARY_DIR}/package)
set(PKG_BIN ${CMAKE_CURRENT_BINARY_DIR}/package/amlfc_vesc.bin)
set(LD ${CMAKE_CURRENT_SOURCE_DIR}/netduinoplus2.ld)

# name, and the slot to leave null (the test of a firmware that lacks one), "lisp" (the lisp
# extension's test: its calls, printed, then exit), or nothing.
function(standin name leave_out)
  add_executable(${name} main.cpp board.cpp os.cpp lisp.cpp slots.cpp package_blob.S)
  add_dependencies(${name} amlfc_vesc)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${LD})
  set_source_files_properties(package_blob.S PROPERTIES OBJECT_DEPENDS ${PKG_BIN}
                              COMPILE_DEFINITIONS AMLFC_VESC_PACKAGE_BIN="${PKG_BIN}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../include
                                             ${CMAKE_CURRENT_SOURCE_DIR}/../../vesc/include)
  target_compile_definitions(${name} PRIVATE AMLFC_VESC_TABLE_ADDR=${AMLFC_VESC_TABLE_ADDR})
  if(leave_out STREQUAL "lisp")
    target_compile_definitions(${name} PRIVATE AMLFC_STANDIN_LISP_TEST)
  elseif(leave_out)
    target_compile_definitions(${name} PRIVATE AMLFC_STANDIN_LEAVE_OUT=${leave_out})
  endif()
  target_compile_options(${name} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-O2 -fno-exceptions -fno-rtti
    -fno-threadsafe-statics -fno-use-cxa-atexit -fno-math-errno -ffp-contract=off -ffunction-sections
    -fdata-sections -Wall -Wextra>)
  target_link_options(${name} PRIVATE -T ${LD} -nostartfiles -nostdlib -Wl,--gc-sections
    -Wl,--no-warn-rwx-segments)
  target_link_libraries(${name} PRIVATE -Wl,--start-group m c_nano gcc -Wl,--end-group)
endfunction()
standin(amlfc_vesc_standin "")
standin(amlfc_vesc_standin_no_current mc_set_current)
standin(amlfc_vesc_standin_lisp lisp)
