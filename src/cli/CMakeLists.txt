add_executable(neckval main.cpp verb_simulate.cpp verb_run.cpp verb_baseline.cpp verb_diagnose.cpp verb_compare.cpp verb_filter.cpp verb_criteria.cpp verb_sweep.cpp verb_calibrate.cpp)
target_link_libraries(neckval PRIVATE neckval_diagnose neckval_report neckval_pipeline neckval_io neckval_sim neckval_score neckval_signal nlohmann_json::nlohmann_json CLI11::CLI11 neckval_warnings)
# The binary is build/neckval (README, tests and CI call it there).
set_target_properties(neckval PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(neckval PRIVATE NECKVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Distributed sweeps (neckval sweep --mpi under mpirun): optional, the
# project builds without MPI (scripts/install-deps.sh installs OpenMPI).
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(neckval PRIVATE MPI::MPI_CXX)
  set_source_files_properties(verb_sweep.cpp PROPERTIES COMPILE_DEFINITIONS NECKVAL_HAVE_MPI)
endif()
# The code version a parameter set records (neckval calibrate): the commit
# at configure time; a new commit re-runs the configure step (its HEAD log
# is a configure dependency), so the define follows the checkout.
find_package(Git QUIET)
set(NECKVAL_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --absolute-git-dir WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _gitdir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_rc EQUAL 0 AND _commit)
    set(NECKVAL_GIT_COMMIT "git ${_commit}")
  endif()
  if(_gitdir AND EXISTS "${_gitdir}/logs/HEAD")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_gitdir}/logs/HEAD")
  endif()
endif()
set_source_files_properties(verb_calibrate.cpp PROPERTIES COMPILE_DEFINITIONS "NECKVAL_CODE_VERSION=\"${PROJECT_VERSION} ${NECKVAL_GIT_COMMIT}\"")
