# CMake build of the pysmooth C library: a static and a shared libpysmooth,
# installed with the public header, a pkg-config file (pysmooth.pc) and a
# CMake package config, so that either of
#     pkg-config --cflags --libs pysmooth
#     find_package(pysmooth) + target_link_libraries(app pysmooth::pysmooth)
# works from the install prefix.
#
#   cmake -S csrc -B /tmp/build -DCMAKE_INSTALL_PREFIX=/opt/pysmooth
#   cmake --build /tmp/build && ctest --test-dir /tmp/build
#   cmake --install /tmp/build
#
# Sources: every csrc/src/*.c, the same glob as csrc/Makefile and the cffi
# build (pysmooth/_build.py), so the three always compile the same code.
cmake_minimum_required(VERSION 3.13)

# The version lives in the header only (PS_VERSION_MAJOR / PS_VERSION_MINOR).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/pysmooth.h" _ps_version_lines
     REGEX "^#define PS_VERSION_(MAJOR|MINOR) +[0-9]+")
foreach(_line IN LISTS _ps_version_lines)
  if(_line MATCHES "^#define PS_VERSION_(MAJOR|MINOR) +([0-9]+)")
    set(_ps_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
  endif()
endforeach()
if(NOT DEFINED _ps_MAJOR OR NOT DEFINED _ps_MINOR)
  message(FATAL_ERROR "PS_VERSION_MAJOR / PS_VERSION_MINOR not found in include/pysmooth.h")
endif()

project(pysmooth VERSION ${_ps_MAJOR}.${_ps_MINOR} LANGUAGES C
        DESCRIPTION "Signal processing on meshes, graphs and grids (C99 kernels)")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(PYSMOOTH_BUILD_SHARED "Build the shared library (pysmooth::pysmooth)" ON)
option(PYSMOOTH_BUILD_STATIC "Build the static library (pysmooth::pysmooth_static)" ON)
option(PYSMOOTH_BUILD_TESTS "Build the C unit tests (ctest)" ON)
option(PYSMOOTH_BUILD_EXAMPLES "Build csrc/examples" ON)
option(PYSMOOTH_WERROR "Treat warnings as errors" OFF)
option(PYSMOOTH_OPENMP "Run the kernels' row loops on OpenMP threads when OpenMP is found" ON)

if(NOT PYSMOOTH_BUILD_SHARED AND NOT PYSMOOTH_BUILD_STATIC)
  message(FATAL_ERROR "enable PYSMOOTH_BUILD_SHARED or PYSMOOTH_BUILD_STATIC")
endif()

file(GLOB PYSMOOTH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.c")
list(SORT PYSMOOTH_SOURCES)
file(GLOB PYSMOOTH_PRIVATE_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.h")
# For tests that compare the source lists of the three builds.
set(_ps_names "")
foreach(_src IN LISTS PYSMOOTH_SOURCES)
  get_filename_component(_name "${_src}" NAME)
  string(APPEND _ps_names "${_name}\n")
endforeach()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/pysmooth_sources.txt" "${_ps_names}")

# Compiler flags: the list in cflags.txt, shared with csrc/Makefile and the
# cffi build (pysmooth/_build.py; tests/test_packaging.py checks all three).
# Its -O level applies unless the build type chooses its own (Debug,
# RelWithDebInfo, MinSizeRel); GCC-style flags only (not MSVC).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/cflags.txt" _ps_cflag_lines)
set(PYSMOOTH_CFLAGS "")
foreach(_line IN LISTS _ps_cflag_lines)
  if(NOT _line MATCHES "^[ \t]*(#|$)")
    separate_arguments(_flags UNIX_COMMAND "${_line}")
    list(APPEND PYSMOOTH_CFLAGS ${_flags})
  endif()
endforeach()
if(NOT PYSMOOTH_CFLAGS)
  message(FATAL_ERROR "no flags read from cflags.txt")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             "${CMAKE_CURRENT_SOURCE_DIR}/cflags.txt")
set(_ps_own_opt "$<OR:$<CONFIG:Debug>,$<CONFIG:RelWithDebInfo>,$<CONFIG:MinSizeRel>>")
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set(PYSMOOTH_COMPILE_FLAGS "")
  foreach(_flag IN LISTS PYSMOOTH_CFLAGS)
    if(_flag MATCHES "^-O")
      list(APPEND PYSMOOTH_COMPILE_FLAGS "$<$<NOT:${_ps_own_opt}>:${_flag}>")
    else()
      list(APPEND PYSMOOTH_COMPILE_FLAGS "${_flag}")
    endif()
  endforeach()
  if(PYSMOOTH_WERROR)
    list(APPEND PYSMOOTH_COMPILE_FLAGS -Werror)
  endif()
else()
  set(PYSMOOTH_COMPILE_FLAGS "")
endif()
# For tests that compare the flags of the three builds.
string(REPLACE ";" "\n" _ps_flag_text "${PYSMOOTH_CFLAGS}")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/pysmooth_cflags.txt" "${_ps_flag_text}\n")

# libm, where the platform has it separately (not MSVC, not macOS).
find_library(PYSMOOTH_LIBM m)
set(PYSMOOTH_LINK_LIBS "")
set(PYSMOOTH_PC_LIBS_PRIVATE "")
if(PYSMOOTH_LIBM)
  set(PYSMOOTH_LINK_LIBS m)
  set(PYSMOOTH_PC_LIBS_PRIVATE "-lm")
endif()

# OpenMP, as the Makefile (-fopenmp) and the cffi build do when available.
set(PYSMOOTH_HAVE_OPENMP OFF)
if(PYSMOOTH_OPENMP)
  find_package(OpenMP COMPONENTS C)
  if(OpenMP_C_FOUND)
    set(PYSMOOTH_HAVE_OPENMP ON)
    # a static libpysmooth needs the OpenMP runtime at the final link
    string(APPEND PYSMOOTH_PC_LIBS_PRIVATE " ${OpenMP_C_FLAGS}")
    string(STRIP "${PYSMOOTH_PC_LIBS_PRIVATE}" PYSMOOTH_PC_LIBS_PRIVATE)
  endif()
endif()
message(STATUS "pysmooth: OpenMP ${PYSMOOTH_HAVE_OPENMP}")

set(_ps_targets "")
function(pysmooth_library target kind)
  add_library(${target} ${kind} ${PYSMOOTH_SOURCES} ${PYSMOOTH_PRIVATE_HEADERS})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME pysmooth
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE ${PYSMOOTH_COMPILE_FLAGS})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(PYSMOOTH_LINK_LIBS)
    # PUBLIC: a static libpysmooth needs -lm at the final link.
    target_link_libraries(${target} PUBLIC ${PYSMOOTH_LINK_LIBS})
  endif()
  if(PYSMOOTH_HAVE_OPENMP)
    # PRIVATE: the shared library carries its runtime; for the static one
    # CMake still exports it as a link-only dependency.
    target_link_libraries(${target} PRIVATE OpenMP::OpenMP_C)
  endif()
endfunction()

# pysmooth::pysmooth is the shared library when it is built, else the static
# one; pysmooth::pysmooth_static is always the static library when built.
if(PYSMOOTH_BUILD_SHARED)
  pysmooth_library(pysmooth SHARED)
  set_target_properties(pysmooth PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  list(APPEND _ps_targets pysmooth)
  if(PYSMOOTH_BUILD_STATIC)
    pysmooth_library(pysmooth_static STATIC)
    list(APPEND _ps_targets pysmooth_static)
  endif()
else()
  pysmooth_library(pysmooth STATIC)
  list(APPEND _ps_targets pysmooth)
endif()
add_library(pysmooth::pysmooth ALIAS pysmooth)
if(TARGET pysmooth_static)
  add_library(pysmooth::pysmooth_static ALIAS pysmooth_static)
endif()

# ------------------------------------------------------------------ install
install(TARGETS ${_ps_targets} EXPORT pysmoothTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/pysmooth.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(PYSMOOTH_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/pysmooth")
install(EXPORT pysmoothTargets NAMESPACE pysmooth:: DESTINATION ${PYSMOOTH_CMAKE_DIR})
configure_package_config_file(cmake/pysmoothConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/pysmoothConfig.cmake"
  INSTALL_DESTINATION ${PYSMOOTH_CMAKE_DIR})
# The API/ABI changes with the major version while it is 0; SameMinorVersion
# then is the honest compatibility rule.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_ps_compat SameMinorVersion)
else()
  set(_ps_compat SameMajorVersion)
endif()
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/pysmoothConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY ${_ps_compat})
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/pysmoothConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/pysmoothConfigVersion.cmake"
        DESTINATION ${PYSMOOTH_CMAKE_DIR})

# pkg-config: paths relative to the .pc file (${pcfiledir}), so the installed
# tree can be moved; absolute LIBDIR / INCLUDEDIR are kept as they are.
file(RELATIVE_PATH _ps_pc_up
     "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
string(REGEX REPLACE "/$" "" _ps_pc_up "${_ps_pc_up}")
set(PYSMOOTH_PC_PREFIX "\${pcfiledir}/${_ps_pc_up}")
foreach(_kind LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${_kind}}")
    set(PYSMOOTH_PC_${_kind} "${CMAKE_INSTALL_${_kind}}")
  else()
    set(PYSMOOTH_PC_${_kind} "\${prefix}/${CMAKE_INSTALL_${_kind}}")
  endif()
endforeach()
configure_file(pysmooth.pc.in "${CMAKE_CURRENT_BINARY_DIR}/pysmooth.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/pysmooth.pc"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ------------------------------------------------------------------ tests
if(PYSMOOTH_BUILD_TESTS)
  enable_testing()
  file(GLOB _ps_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.c")
  # tests link the static library when there is one (no rpath games)
  if(TARGET pysmooth_static)
    set(_ps_test_lib pysmooth_static)
  else()
    set(_ps_test_lib pysmooth)
  endif()
  foreach(_test IN LISTS _ps_tests)
    get_filename_component(_name "${_test}" NAME_WE)
    add_executable(${_name} "${_test}")
    set_target_properties(${_name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_compile_options(${_name} PRIVATE ${PYSMOOTH_COMPILE_FLAGS})
    target_link_libraries(${_name} PRIVATE ${_ps_test_lib})
    add_test(NAME ${_name} COMMAND ${_name})
  endforeach()
endif()

if(PYSMOOTH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
