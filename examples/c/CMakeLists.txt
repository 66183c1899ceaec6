# Builds the shorefix C examples with CMake against the prebuilt Rust library.
#
#   cmake -S examples/c -B examples/c/build-cmake [-DSHOREFIX_LIB_DIR=...]
#   cmake --build examples/c/build-cmake && ctest --test-dir examples/c/build-cmake
#
# The library is built by `scripts/test-ffi.sh` (or `cargo build -p
# shorefix-ffi --release`, then pass -DSHOREFIX_LIB_DIR=<repo>/target/release).
cmake_minimum_required(VERSION 3.16)
project(shorefix_c_examples LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

set(SHOREFIX_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "shorefix repository root")
set(SHOREFIX_INCLUDE_DIR "${SHOREFIX_ROOT}/include" CACHE PATH "folder of shorefix.h")
set(SHOREFIX_LIB_DIR "${SHOREFIX_ROOT}/target/ffi/release" CACHE PATH
    "folder of libshorefix_ffi.a and libshorefix_ffi.so")

find_package(Threads REQUIRED)

# Static: the archive plus its native dependencies (Libs.private in README.md).
add_library(shorefix::static STATIC IMPORTED)
set_target_properties(shorefix::static PROPERTIES
  IMPORTED_LOCATION "${SHOREFIX_LIB_DIR}/libshorefix_ffi.a"
  INTERFACE_INCLUDE_DIRECTORIES "${SHOREFIX_INCLUDE_DIR}"
  INTERFACE_LINK_LIBRARIES "Threads::Threads;${CMAKE_DL_LIBS};m")

# Shared: cargo's libshorefix_ffi.so carries the installed SONAME,
# libshorefix.so.0, which the programs look for at run time: the build folder
# holds that name as a link to it and is their rpath. (Link by name from its
# folder, so that the link line does not depend on the SONAME.)
file(CREATE_LINK "${SHOREFIX_LIB_DIR}/libshorefix_ffi.so"
     "${CMAKE_CURRENT_BINARY_DIR}/libshorefix.so.0" SYMBOLIC)
add_library(shorefix::shared SHARED IMPORTED)
set_target_properties(shorefix::shared PROPERTIES
  IMPORTED_LOCATION "${SHOREFIX_LIB_DIR}/libshorefix_ffi.so"
  IMPORTED_NO_SONAME TRUE
  INTERFACE_INCLUDE_DIRECTORIES "${SHOREFIX_INCLUDE_DIR}"
  INTERFACE_LINK_LIBRARIES "m")

enable_testing()
foreach(prog example status_test bench lut_example)
  foreach(kind static shared)
    add_executable(${prog}-${kind} ${prog}.c)
    target_compile_options(${prog}-${kind} PRIVATE -Wall -Wextra -Werror -pedantic)
    target_link_libraries(${prog}-${kind} PRIVATE shorefix::${kind})
    if(kind STREQUAL "shared")
      set_target_properties(${prog}-${kind} PROPERTIES BUILD_RPATH "${CMAKE_CURRENT_BINARY_DIR}")
      target_link_directories(${prog}-${kind} PRIVATE "${SHOREFIX_LIB_DIR}")
    endif()
  endforeach()
endforeach()
foreach(kind static shared)
  add_test(NAME example-${kind} COMMAND example-${kind})
  add_test(NAME status_test-${kind} COMMAND status_test-${kind})
endforeach()
