# The examples of libpysmooth.  Built as part of csrc/CMakeLists.txt, or on
# their own against an installed library:
#   cmake -S csrc/examples -B /tmp/ex -DCMAKE_PREFIX_PATH=/opt/pysmooth
cmake_minimum_required(VERSION 3.13)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(pysmooth_examples LANGUAGES C)
  find_package(pysmooth 0.3 REQUIRED)
endif()

add_executable(ps_smooth ps_smooth.c)
set_target_properties(ps_smooth PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(ps_smooth PRIVATE -Wall -Wextra -pedantic)
endif()
target_link_libraries(ps_smooth PRIVATE pysmooth::pysmooth)
find_library(PS_EXAMPLE_LIBM m)
if(PS_EXAMPLE_LIBM)
  target_link_libraries(ps_smooth PRIVATE m)  # the example itself calls cos/acos
endif()
