# Robustness (issue 8): bad input through the CLI, numerical failure inside
# a multi-variant run, interrupts and concurrent runs, determinism of every
# case. The CLI tests run build/neckval, so they depend on it.
neckval_add_test(test_bad_input test_bad_input.cpp LIBS neckval_io)
add_dependencies(test_bad_input neckval)
neckval_add_test(test_numerical_failure test_numerical_failure.cpp LIBS neckval_report nlohmann_json::nlohmann_json)
add_dependencies(test_numerical_failure neckval)
neckval_add_test(test_interrupt test_interrupt.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_interrupt neckval)
# Labelled case_determinism: scripts/test-sanitize.sh leaves it out (a property of
# the results, not of memory safety; each case runs under ASan in case.*).
neckval_add_test(test_determinism test_determinism.cpp LIBS neckval_report PROPERTIES LABELS case_determinism)
# One `neckval run --all` (the full_run fixture) shared read-only by the two
# report tests below: each made its own until stop 14 (150-240 s apiece).
set(NECKVAL_FULL_RUN_DIR ${CMAKE_CURRENT_BINARY_DIR}/full-run)
add_test(NAME full_run
  COMMAND sh -c "rm -rf '${NECKVAL_FULL_RUN_DIR}' && '$<TARGET_FILE:neckval>' run --all --jobs 2 --out '${NECKVAL_FULL_RUN_DIR}'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(full_run PROPERTIES FIXTURES_SETUP full_run TIMEOUT 900)
# The full validation run end to end: every picture index.html shows exists.
neckval_add_test(test_full_report test_full_report.cpp
  PROPERTIES FIXTURES_REQUIRED full_run ENVIRONMENT NECKVAL_FULL_RUN=${NECKVAL_FULL_RUN_DIR})
add_dependencies(test_full_report neckval)
# The report in a real browser (headless Chromium over the DevTools pipe):
# console errors, pictures that do not decode, dead local links; screenshots
# in build/browser/.
neckval_add_test(test_browser_report test_browser_report.cpp LIBS nlohmann_json::nlohmann_json
  PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED full_run ENVIRONMENT NECKVAL_FULL_RUN=${NECKVAL_FULL_RUN_DIR})
add_dependencies(test_browser_report neckval)
# --params and a variant's params key: result.json and the page name the set.
neckval_add_test(test_param_set_cli test_param_set_cli.cpp LIBS neckval_io nlohmann_json::nlohmann_json)
add_dependencies(test_param_set_cli neckval)
# The pages and result.json say which variant is the case's default (in-process, BioSID, three variants).
neckval_add_test(test_report_pages test_report_pages.cpp LIBS neckval_io neckval_report nlohmann_json::nlohmann_json)
