# hoov-edge firmware: portable core, host unit tests (sanitizers), host simulator, fuzzers, and the
# same core + tests cross-compiled for Cortex-M4F and run under qemu-system-arm.
#
#   cmake -S firmware -B firmware/build && cmake --build firmware/build && ctest --test-dir firmware/build
#   cmake -S firmware -B firmware/build-arm -DCMAKE_TOOLCHAIN_FILE=cross/arm-none-eabi.cmake
#   CC=clang cmake -S firmware -B firmware/build-fuzz -DHOOV_FUZZ=ON
cmake_minimum_required(VERSION 3.16)
project(hoov_firmware C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

option(HOOV_SANITIZE "Build host targets with AddressSanitizer + UBSan" ON)
option(HOOV_FUZZ "Build libFuzzer targets (clang)" OFF)

find_package(Python3 COMPONENTS Interpreter REQUIRED)

set(HOOV_WARN -Wall -Wextra -Werror -Wshadow -Wpedantic)
file(GLOB HOOV_CORE_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/src/*.c)

# Test vectors: vectors.json is the source of truth; the header is generated at build time.
set(HOOV_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
add_custom_command(
  OUTPUT ${HOOV_GEN}/hoov_vectors.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HOOV_GEN}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/protocol/vectors_to_c.py
          ${CMAKE_CURRENT_SOURCE_DIR}/protocol/vectors.json ${HOOV_GEN}/hoov_vectors.h
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/protocol/vectors.json ${CMAKE_CURRENT_SOURCE_DIR}/protocol/vectors_to_c.py
  COMMENT "Generating hoov_vectors.h from vectors.json")
add_custom_target(hoov_vectors DEPENDS ${HOOV_GEN}/hoov_vectors.h)

if(CMAKE_CROSSCOMPILING)
  set(HOOV_SANITIZE OFF)
endif()
if(HOOV_SANITIZE)
  set(HOOV_SAN_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
endif()

add_library(hoov_core STATIC ${HOOV_CORE_SRC})
target_include_directories(hoov_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_compile_options(hoov_core PRIVATE ${HOOV_WARN} -Wconversion ${HOOV_SAN_FLAGS})
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(hoov_core PUBLIC m)
endif()

add_library(hoov_fake STATIC host/fake_lsm6dsox.c)
target_include_directories(hoov_fake PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/host)
target_compile_options(hoov_fake PRIVATE ${HOOV_WARN} ${HOOV_SAN_FLAGS})

file(GLOB HOOV_TEST_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.c)
add_executable(hoov_core_tests ${HOOV_TEST_SRC})
add_dependencies(hoov_core_tests hoov_vectors)
target_include_directories(hoov_core_tests PRIVATE ${HOOV_GEN} ${CMAKE_CURRENT_SOURCE_DIR}/tests)
target_compile_options(hoov_core_tests PRIVATE ${HOOV_WARN} ${HOOV_SAN_FLAGS})
target_link_libraries(hoov_core_tests PRIVATE hoov_core hoov_fake ${HOOV_SAN_FLAGS})

enable_testing()
if(CMAKE_CROSSCOMPILING)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cross/mps2.cmake)
else()
  add_test(NAME hoov_core_tests COMMAND hoov_core_tests)
  add_executable(hoov_sim host/hoov_sim.c)
  target_compile_options(hoov_sim PRIVATE ${HOOV_WARN} ${HOOV_SAN_FLAGS})
  target_compile_definitions(hoov_sim PRIVATE _XOPEN_SOURCE=700 _DEFAULT_SOURCE)
  target_link_libraries(hoov_sim PRIVATE hoov_core hoov_fake m ${HOOV_SAN_FLAGS})
endif()

if(HOOV_FUZZ)
  foreach(target fuzz_serial_rx fuzz_cmd)
    add_executable(${target} fuzz/${target}.c ${HOOV_CORE_SRC} host/fake_lsm6dsox.c)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core/include
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/host)
    target_compile_options(${target} PRIVATE ${HOOV_WARN} -fsanitize=fuzzer,address,undefined
                                              -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${target} PRIVATE m)
  endforeach()
endif()
