# Which Simbody neckval links, and the target neckval_simbody that carries
# its NDEBUG setting to everything including Simbody's headers (issue 20).
#
# Default: Debian's libsimbody, built without NDEBUG (checked). Some classes
# change layout with NDEBUG (State's CacheEntryInfo, src/cli/simbody_guard.h),
# so all code that includes Simbody is compiled with -UNDEBUG in every build
# type, or it crashes.
# NECKVAL_FAST_SIMBODY=ON: the same Debian source package built as Release
# (NDEBUG, -O2) by scripts/build-fast-simbody.sh into a cache folder; code
# including Simbody then gets -DNDEBUG in every build type. Same results,
# 1.6-2.5x fewer instructions (bench/README.md).
# Either way a configure-time try_run and neckval's start-up check compare
# the library's own build type with the headers' NDEBUG and refuse a
# mismatch with a message.
option(NECKVAL_FAST_SIMBODY "Link the release-built Simbody of scripts/build-fast-simbody.sh" OFF)
set(NECKVAL_FAST_SIMBODY_PREFIX "" CACHE PATH
    "Install prefix of the release-built Simbody (empty: what scripts/build-fast-simbody.sh --print-prefix says)")

set(_neckval_fast_script ${PROJECT_SOURCE_DIR}/scripts/build-fast-simbody.sh)
if(NECKVAL_FAST_SIMBODY_PREFIX)
  set(_neckval_fast_prefix ${NECKVAL_FAST_SIMBODY_PREFIX})
else()
  execute_process(COMMAND bash ${_neckval_fast_script} --print-prefix
                  OUTPUT_VARIABLE _neckval_fast_prefix OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    set(_neckval_fast_prefix "")
  endif()
endif()
set(_neckval_fast_marker ${_neckval_fast_prefix}/neckval-simbody.txt)

# Switching builds in one build folder: forget the other one's config.
if(DEFINED _NECKVAL_FAST_SIMBODY_WAS AND NOT _NECKVAL_FAST_SIMBODY_WAS STREQUAL "${NECKVAL_FAST_SIMBODY}")
  unset(Simbody_DIR CACHE)
endif()
set(_NECKVAL_FAST_SIMBODY_WAS "${NECKVAL_FAST_SIMBODY}" CACHE INTERNAL "")

if(NECKVAL_FAST_SIMBODY)
  if(NOT EXISTS ${_neckval_fast_marker})
    message(FATAL_ERROR "NECKVAL_FAST_SIMBODY=ON but no finished release-built Simbody in "
            "'${_neckval_fast_prefix}' (no neckval-simbody.txt): run scripts/install-deps.sh --fast-simbody "
            "(or set NECKVAL_FAST_SIMBODY_PREFIX)")
  endif()
  file(STRINGS ${_neckval_fast_marker} _ndebug REGEX "^ndebug=")
  if(NOT _ndebug STREQUAL "ndebug=1")
    message(FATAL_ERROR "${_neckval_fast_marker}: expected ndebug=1 (a Release build), found '${_ndebug}'")
  endif()
  find_package(Simbody REQUIRED CONFIG PATHS ${_neckval_fast_prefix} NO_DEFAULT_PATH)
  set(NECKVAL_SIMBODY_NDEBUG 1)
  set(_neckval_ndebug_flag -DNDEBUG)
  message(STATUS "Simbody: release build (NDEBUG) from ${_neckval_fast_prefix}")
else()
  find_package(Simbody REQUIRED)
  set(NECKVAL_SIMBODY_NDEBUG 0)
  set(_neckval_ndebug_flag -UNDEBUG)
  message(STATUS "Simbody: Debian's checked build (without NDEBUG) from ${Simbody_LIB_DIR}")
endif()

add_library(neckval_simbody INTERFACE)
target_include_directories(neckval_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_link_libraries(neckval_simbody INTERFACE ${Simbody_LIBRARIES})
target_compile_options(neckval_simbody INTERFACE ${_neckval_ndebug_flag})
target_compile_definitions(neckval_simbody INTERFACE NECKVAL_SIMBODY_NDEBUG=${NECKVAL_SIMBODY_NDEBUG})
if(NECKVAL_FAST_SIMBODY AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 false positive once NDEBUG lets it inline Rotation's default
  # constructor: Mat<3,3>::updDiag() is a Vec<3,double,4> view (stride 4
  # over 9 elements) that it sizes as 12 doubles; -isystem does not hide
  # warnings raised after inlining. Only in this build: the default build
  # keeps -Warray-bounds for our code.
  target_compile_options(neckval_simbody INTERFACE -Wno-array-bounds)
endif()

# Configure-time check: the library found, as loaded, against the headers
# compiled with this NDEBUG setting (the test neckval runs at start-up).
# Rerun when the library changes (its file, not just the option).
get_target_property(_neckval_common_lib SimTKcommon LOCATION)
file(TIMESTAMP ${_neckval_common_lib} _stamp)
set(_check_key "${_neckval_common_lib};${_stamp};${NECKVAL_SIMBODY_NDEBUG}")
if(NOT NECKVAL_SIMBODY_CHECKED STREQUAL _check_key)
  try_run(_run_rc _compile_ok ${CMAKE_BINARY_DIR}/simbody-ndebug-check
          ${PROJECT_SOURCE_DIR}/cmake/check_simbody_ndebug.cpp
          CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${Simbody_INCLUDE_DIR};${PROJECT_SOURCE_DIR}/src"
          COMPILE_DEFINITIONS ${_neckval_ndebug_flag} -DNECKVAL_SIMBODY_NDEBUG=${NECKVAL_SIMBODY_NDEBUG}
          LINK_LIBRARIES ${Simbody_LIBRARIES}
          CXX_STANDARD 17
          COMPILE_OUTPUT_VARIABLE _compile_out RUN_OUTPUT_VARIABLE _run_out)
  if(NOT _compile_ok)
    message(FATAL_ERROR "Simbody NDEBUG check (cmake/check_simbody_ndebug.cpp) did not build:\n${_compile_out}")
  endif()
  if(NOT _run_rc EQUAL 0)
    string(STRIP "${_run_out}" _run_out)
    message(FATAL_ERROR "Simbody NDEBUG check refuses this library: ${_run_out}")
  endif()
  set(NECKVAL_SIMBODY_CHECKED "${_check_key}" CACHE INTERNAL "library whose NDEBUG setting was checked")
  message(STATUS "Simbody NDEBUG check: the library matches (NDEBUG=${NECKVAL_SIMBODY_NDEBUG})")
endif()

# For the refusal tests (tests of the start-up check, CMakeLists.txt): the
# library folder of the OTHER build, when it exists on this machine.
if(NECKVAL_FAST_SIMBODY)
  find_path(NECKVAL_OTHER_SIMBODY_LIB_DIR libSimTKcommon.so.${Simbody_VERSION_MAJOR}.${Simbody_VERSION_MINOR}
            PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH NO_CACHE)
  if(NECKVAL_OTHER_SIMBODY_LIB_DIR)
    get_filename_component(NECKVAL_OTHER_SIMBODY_LIB_DIR ${NECKVAL_OTHER_SIMBODY_LIB_DIR} ABSOLUTE)  # no trailing /
  endif()
elseif(EXISTS ${_neckval_fast_marker})
  set(NECKVAL_OTHER_SIMBODY_LIB_DIR ${_neckval_fast_prefix}/lib)
endif()
