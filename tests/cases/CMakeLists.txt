# Per-case regression: one ctest test per case folder (cases/*/case.toml),
# each comparing a fresh run with the case's expected.json. Adding a case
# adds its test; no C++ needed. A failing case leaves its report (simulated
# series and plots beside the reference) in build/case-failures/<case>.
file(GLOB NECKVAL_CASE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cases/*/case.toml)
foreach(case_file ${NECKVAL_CASE_FILES})
  get_filename_component(case_dir ${case_file} DIRECTORY)
  get_filename_component(case_id ${case_dir} NAME)
  add_test(NAME case.${case_id}
           COMMAND neckval baseline ${case_dir} --out ${PROJECT_BINARY_DIR}/case-failures/${case_id} --jobs 2
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(case.${case_id} PROPERTIES LABELS "case" TIMEOUT 900)
endforeach()

# The seeds' stated directions and sizes, each a test or a documented
# conflict (docs/source-statements.md lists them with their seed lines).
neckval_add_test(test_case_findings test_case_findings.cpp LIBS neckval_pipeline)

# The regression check's own rules (peak-time spread, phase-score step, the
# tube for a jump) and planted changes on copies of a case (each must fail
# the check; through the CLI, a failure must leave its series and plots).
neckval_add_test(test_baseline_check test_baseline_check.cpp LIBS neckval_pipeline neckval_report)
add_dependencies(test_baseline_check neckval)  # BaselineCli runs the binary

# checkRequirement, each kind on closed-form series.
neckval_add_test(test_check_requirement test_check_requirement.cpp LIBS neckval_pipeline)
# The 49 CFR 572.7 pendulum kinds (pulse corridor, reversal) on hand-made pulses.
neckval_add_test(test_pulse_requirements test_pulse_requirements.cpp LIBS neckval_pipeline)
neckval_add_test(test_case_data test_case_data.cpp LIBS neckval_pipeline)

# The NBDL frontal data's conventions (8, 12, 15 g), on the measured files.
neckval_add_test(test_nbdl_conventions test_nbdl_conventions.cpp LIBS neckval_io)

# The NBDL 8 g blind prediction: run unscored, then scored after the
# README's drop-in (tried with the 12 g files as a stand-in; needs python3).
neckval_add_test(test_nbdl_blind_prediction test_nbdl_blind_prediction.cpp LIBS neckval_report)

# Issue 14's head lag on variant calibrated_lag (15 g fitted, 12 g predicted).
neckval_add_test(test_nbdl_head_lag test_nbdl_head_lag.cpp LIBS neckval_pipeline)

# The human ceiling and the model against each run (pipeline/run_scores.h).
neckval_add_test(test_run_scores test_run_scores.cpp LIBS neckval_pipeline)

# docs/source-statements.md against the tests, the cases' requirements and
# the seeds' lines (the table of every source statement and its check).
neckval_add_test(test_statements_table test_statements_table.cpp)
neckval_add_test(test_injury_outputs test_injury_outputs.cpp LIBS neckval_pipeline neckval_model)

# Kang 2018 side: the settled start, and the data's base Fy against momentum.
neckval_add_test(test_kang_side test_kang_side.cpp LIBS neckval_pipeline)
neckval_add_test(test_kang_twist test_kang_twist.cpp LIBS neckval_pipeline)
