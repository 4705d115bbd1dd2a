# Hidden-effect suite: truths from the independent path (tests/common/truth)
# with a drawn effect and lab noise, diagnosed blind (12 diagnoses).
neckval_add_test(test_hidden_effects test_hidden_effects.cpp LIBS neckval_truth_trial)
neckval_add_test(test_effects test_effects.cpp LIBS neckval_diagnose)
neckval_add_test(test_stories test_stories.cpp LIBS neckval_diagnose neckval_truth_trial)
neckval_add_test(test_calibration test_calibration.cpp LIBS neckval_diagnose)
# NBDL base_rotation hidden/absent and the four living-neck effects hidden,
# all on the independent truth (truth/nbdl_truth): six 10-body diagnoses,
# minutes each on a loaded 2-core machine (see the file); label slow:
# `ctest -LE slow` leaves it out.
neckval_add_test(test_hidden_base_rotation test_hidden_base_rotation.cpp LIBS neckval_truth_trial
                 PROPERTIES LABELS slow TIMEOUT 1800)
neckval_add_test(test_diagnosis_page test_diagnosis_page.cpp LIBS neckval_diagnose)
neckval_add_test(test_verdict test_verdict.cpp LIBS neckval_diagnose)
neckval_add_test(test_check_case test_check_case.cpp LIBS neckval_diagnose)
# Issue 15: a sparse reference compared at its own points (closed form: a half-sine).
neckval_add_test(test_fit_points test_fit_points.cpp LIBS neckval_diagnose)
# The fit's search on closed-form objectives: a polish never returns worse than its start, the profile walk (issue 15).
neckval_add_test(test_fit_search test_fit_search.cpp LIBS neckval_diagnose)
# Issue 15: the independent truth generator and a 2-draw CI subset of
# bench/truth_bench (a fixed seed; NECKVAL_TRUTH_SEED tries another); about 2 diagnoses.
neckval_add_test(test_truth_draws test_truth_draws.cpp LIBS neckval_truth_trial PROPERTIES LABELS truth TIMEOUT 900)
# Issue 15: a verdict a gate decided carries the evidence's confidence (one VDT L7 truth draw, about 6 s).
neckval_add_test(test_gated_confidence test_gated_confidence.cpp LIBS neckval_truth_trial)
# Issue 15: a damping ramp ending late timed within 5 ms (one BioSID truth draw, one candidate).
neckval_add_test(test_onset_search test_onset_search.cpp LIBS neckval_truth_trial)
neckval_add_test(test_effects_living test_effects_living.cpp LIBS neckval_diagnose neckval_io)
# neckval diagnose on a sparse digitised reference (about 40 s of CPU).
add_test(NAME diagnosis.sparse_digitised_reference
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_diagnose_sparse.sh $<TARGET_FILE:neckval> ${PROJECT_SOURCE_DIR})
# neckval diagnose on the measured NBDL 15 g runs, checked on held-out runs
# and the 12 g case (about 80 s of CPU, two threads).
add_test(NAME diagnosis.nbdl_measured_names_shear_compliance
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_diagnose_nbdl_measured.sh $<TARGET_FILE:neckval> ${PROJECT_SOURCE_DIR})
set_tests_properties(diagnosis.nbdl_measured_names_shear_compliance PROPERTIES LABELS "diagnosis;slow" PROCESSORS 2 TIMEOUT 1800)
