add_executable(neckval main.cpp verb_simulate.cpp verb_run.cpp verb_baseline.cpp verb_diagnose.cpp verb_compare.cpp verb_filter.cpp verb_criteria.cpp verb_sweep.cpp verb_calibrate.cpp)
target_link_libraries(neckval PRIVATE neckval_diagnose neckval_report neckval_pipeline neckval_io neckval_sim neckval_score neckval_signal neckval_simbody nlohmann_json::nlohmann_json CLI11::CLI11 neckval_warnings)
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
