# Independent truth for hidden-effect tests and bench/truth_bench (issue 15):
# seed 003's equations solved without Simbody or diagnose/, and a
# measurement model. Must not link neckval_diagnose.
add_library(neckval_truth STATIC biosid_truth.cpp vdt_truth.cpp vdt_b9_truth.cpp nbdl_truth.cpp measure.cpp draw.cpp)
target_include_directories(neckval_truth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(neckval_truth PUBLIC neckval_model_spec neckval_signal nlohmann_json::nlohmann_json PRIVATE neckval_warnings)
# The harness that diagnoses a drawn truth (bench and CI subset): links the diagnosis.
add_library(neckval_truth_trial STATIC trial.cpp)
target_link_libraries(neckval_truth_trial PUBLIC neckval_truth neckval_diagnose PRIVATE neckval_warnings)
