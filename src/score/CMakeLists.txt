# Scoring: ISO/TS 18571, other comparison metrics, injury criteria. No Simbody.
add_library(neckval_score STATIC
  iso18571.cpp
  metrics.cpp
  compare.cpp
  injury.cpp)
target_include_directories(neckval_score PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(neckval_score PUBLIC neckval_signal PRIVATE neckval_warnings)
