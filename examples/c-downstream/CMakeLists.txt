# A downstream project: builds locate.c against an installed shorefix found by
# its CMake package, linked shared and static.
#
#   cmake -S examples/c-downstream -B build -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build          # build/locate-shared, build/locate-static
cmake_minimum_required(VERSION 3.16)
project(shorefix_downstream LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

find_package(shorefix 0.1 REQUIRED)

add_executable(locate-shared locate.c)
target_link_libraries(locate-shared PRIVATE shorefix::shorefix)

add_executable(locate-static locate.c)
target_link_libraries(locate-static PRIVATE shorefix::shorefix_static)

foreach(t locate-shared locate-static)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Werror -pedantic)
endforeach()
