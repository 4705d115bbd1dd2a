add_library(neckval_io STATIC units.cpp csv.cpp atomic_file.cpp spec_io.cpp drive_io.cpp toml_fields.cpp interrupt.cpp param_range.cpp parallel.cpp
            param_set.cpp version.cpp peer_scores.cpp)
target_include_directories(neckval_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)
target_link_libraries(neckval_io PUBLIC neckval_model_spec Threads::Threads PRIVATE tomlplusplus::tomlplusplus fmt::fmt neckval_warnings)
# The version and git commit, regenerated at every build (cmake/version.cmake
# rewrites the header only when they change).
find_package(Git QUIET)
set(NECKVAL_VERSION_HEADER ${PROJECT_BINARY_DIR}/generated/neckval_version.h)
add_custom_target(neckval_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${NECKVAL_VERSION_HEADER}
          -DVERSION=${PROJECT_VERSION} -DGIT=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${NECKVAL_VERSION_HEADER}
  COMMENT "neckval version header")
add_dependencies(neckval_io neckval_version_header)
target_include_directories(neckval_io PRIVATE ${PROJECT_BINARY_DIR}/generated)
