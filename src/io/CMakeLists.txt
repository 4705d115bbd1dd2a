add_library(neckval_io STATIC units.cpp csv.cpp atomic_file.cpp spec_io.cpp interrupt.cpp param_range.cpp parallel.cpp param_set.cpp)
target_include_directories(neckval_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)
target_link_libraries(neckval_io PUBLIC neckval_model_spec Threads::Threads PRIVATE tomlplusplus::tomlplusplus neckval_warnings)
