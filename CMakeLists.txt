# Builds the shorefix C library with cargo and installs it as a C library:
#
#   cmake -S . -B build && cmake --build build && cmake --install build --prefix PREFIX
#
# installs
#   PREFIX/include/shorefix.h
#   PREFIX/lib/libshorefix.a                 (static; needs Libs.private below)
#   PREFIX/lib/libshorefix.so -> libshorefix.so.0 -> libshorefix.so.0.1.0
#                                            (SONAME libshorefix.so.0)
#   PREFIX/lib/pkgconfig/shorefix.pc         (pkg-config shorefix [--static])
#   PREFIX/lib/cmake/shorefix/               (find_package(shorefix 0.1):
#                                             shorefix::shorefix, shorefix::shorefix_static)
#
# The library is crates/shorefix-ffi built by `cargo build --release -p
# shorefix-ffi` with panic = "abort" (docs/c-abi.md). Options:
#   -DSHOREFIX_CARGO=...              the cargo to run (default: cargo on PATH)
#   -DSHOREFIX_CARGO_TARGET_DIR=...   cargo's target folder (default: BUILD/cargo)
#   -DSHOREFIX_CARGO_FEATURES=...     cargo features (default: the crate's, `lut`
#                                     and `camera-file`)
# The installed files are relocatable: shorefix.pc and the CMake package find
# the prefix from where they lie, so --prefix at install time is enough.
cmake_minimum_required(VERSION 3.16)

# The version is the workspace's (Cargo.toml [workspace.package]), the one
# cargo gives the crate and the header's SF_VERSION_*.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml" _shorefix_version_line
     REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"$" LIMIT_COUNT 1)
if(NOT _shorefix_version_line MATCHES "\"([0-9]+\\.[0-9]+\\.[0-9]+)\"")
  message(FATAL_ERROR "Cargo.toml: no `version = \"X.Y.Z\"` line in [workspace.package]")
endif()
set(_shorefix_version "${CMAKE_MATCH_1}")
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml" _shorefix_url_line
     REGEX "^repository = \"[^\"]*\"$" LIMIT_COUNT 1)
string(REGEX REPLACE "^repository = \"([^\"]*)\"$" "\\1" SHOREFIX_URL "${_shorefix_url_line}")

project(shorefix VERSION ${_shorefix_version} LANGUAGES C
        DESCRIPTION "pixel <-> latitude/longitude on the sea surface for a fixed shore camera")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_program(SHOREFIX_CARGO cargo REQUIRED)
set(SHOREFIX_CARGO_TARGET_DIR "${CMAKE_BINARY_DIR}/cargo" CACHE PATH "cargo's target folder")
set(SHOREFIX_CARGO_FEATURES "" CACHE STRING "cargo features of shorefix-ffi (empty: the defaults)")

set(_cargo_lib "${SHOREFIX_CARGO_TARGET_DIR}/release")
set(_lib "${CMAKE_BINARY_DIR}/lib")
set(_soname "libshorefix.so.${PROJECT_VERSION_MAJOR}")
set(_real "libshorefix.so.${PROJECT_VERSION}")

set(_features)
if(SHOREFIX_CARGO_FEATURES)
  set(_features --features "${SHOREFIX_CARGO_FEATURES}")
endif()

# cargo decides itself what is out of date, so it runs on every build; the
# library files are then copied under their installed names.
add_custom_target(shorefix_cargo ALL
  COMMAND ${CMAKE_COMMAND} -E env
          CARGO_TARGET_DIR=${SHOREFIX_CARGO_TARGET_DIR}
          CARGO_PROFILE_RELEASE_PANIC=abort
          ${SHOREFIX_CARGO} build --release -p shorefix-ffi --lib ${_features}
          --manifest-path ${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_lib}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_cargo_lib}/libshorefix_ffi.a ${_lib}/libshorefix.a
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_cargo_lib}/libshorefix_ffi.so ${_lib}/${_real}
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${_real} ${_lib}/${_soname}
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${_soname} ${_lib}/libshorefix.so
  BYPRODUCTS ${_lib}/libshorefix.a ${_lib}/${_real} ${_lib}/${_soname} ${_lib}/libshorefix.so
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "cargo build --release -p shorefix-ffi"
  VERBATIM)

# What a program linking the static library needs besides it (pkg-config's
# Libs.private): `cargo rustc -p shorefix-ffi --release --lib --crate-type
# staticlib -- --print native-static-libs` on x86_64 Linux prints
# -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc; scripts/test-install.sh checks
# this list against it.
set(SHOREFIX_LIBS_PRIVATE "-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc")

# Relocatable: the prefix relative to the folder each file is installed in.
file(RELATIVE_PATH _pc_to_prefix "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
file(RELATIVE_PATH _cmake_to_prefix "/p/${CMAKE_INSTALL_LIBDIR}/cmake/shorefix" "/p")
string(REGEX REPLACE "/$" "" _pc_to_prefix "${_pc_to_prefix}")
string(REGEX REPLACE "/$" "" _cmake_to_prefix "${_cmake_to_prefix}")
configure_file(cmake/shorefix.pc.in ${CMAKE_BINARY_DIR}/shorefix.pc @ONLY)
configure_file(cmake/shorefixConfig.cmake.in ${CMAKE_BINARY_DIR}/shorefixConfig.cmake @ONLY)
# A minor version only adds to the ABI (docs/c-abi.md, "ABI policy"): a
# request for 0.1 is met by 0.1.x and any later 0.y, never by 1.x.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/shorefixConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)

install(FILES include/shorefix.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${_lib}/libshorefix.a DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(PROGRAMS ${_lib}/${_real} DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Installed as symbolic links (file(INSTALL) keeps links as links).
install(FILES ${_lib}/${_soname} ${_lib}/libshorefix.so DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${CMAKE_BINARY_DIR}/shorefix.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES ${CMAKE_BINARY_DIR}/shorefixConfig.cmake
              ${CMAKE_BINARY_DIR}/shorefixConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shorefix)
