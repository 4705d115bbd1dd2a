# Results are identical at any thread count: the full BioSID case (four
# variants) run at --jobs 1 and --jobs 2 must give byte-identical
# result.json files; a Monte Carlo sweep at --jobs 1 and 2 byte-identical
# tables. (Speed is measured in bench/, never asserted here.)
add_test(NAME perf_determinism.run_jobs_1_vs_2
         COMMAND ${CMAKE_COMMAND} -DNECKVAL=$<TARGET_FILE:neckval>
                 -DCASE=${PROJECT_SOURCE_DIR}/cases/biosid-lateral-hnp
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_jobs.cmake
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME perf_determinism.sweep_jobs_1_vs_2
         COMMAND ${CMAKE_COMMAND} -DNECKVAL=$<TARGET_FILE:neckval>
                 -DCASE=${PROJECT_SOURCE_DIR}/cases/biosid-lateral-hnp
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/sweep -DSWEEP=1
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_jobs.cmake
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(perf_determinism.run_jobs_1_vs_2 perf_determinism.sweep_jobs_1_vs_2
                     PROPERTIES LABELS "determinism" TIMEOUT 600)
# The same sweep on 2 MPI ranks (OpenMPI's mpiexec), when the build has MPI.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME perf_determinism.sweep_threads_vs_mpi2
           COMMAND ${CMAKE_COMMAND} -DNECKVAL=$<TARGET_FILE:neckval>
                   -DCASE=${PROJECT_SOURCE_DIR}/cases/biosid-lateral-hnp
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/sweep_mpi -DSWEEP=1 -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_jobs.cmake
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(perf_determinism.sweep_threads_vs_mpi2 PROPERTIES LABELS "determinism" TIMEOUT 600)
  if(NECKVAL_SANITIZE)
    # OpenMPI's own allocations, suppressed by library name: the full unwind
    # reaches them (the fast one stops in OpenMPI's frame-pointer-less code).
    set_tests_properties(perf_determinism.sweep_threads_vs_mpi2 PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=fast_unwind_on_malloc=0:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-openmpi.supp")
  endif()
endif()
