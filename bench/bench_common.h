// Shared helpers of the benchmark suite: the case folders, loaded once, and
// the counters every benchmark reports.
#pragma once
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "model/spec.h"

namespace neckval::bench {

// Every cases/<id>/case.toml that loads (a case another engineer is still
// writing is skipped with a note on stderr), sorted by id.
const std::vector<CaseSpec>& allCases();
const CaseSpec* findCase(const std::string& id);

// The counters of every benchmark: simulated time per wall second
// ("sim_s_per_s", a rate over the benchmark's real time) and derivative
// evaluations per simulation ("evals_per_sim").
inline void setCounters(benchmark::State& st, double simulated_seconds_total, double evaluations_total,
                        double simulations_total) {
    st.counters["sim_s_per_s"] = benchmark::Counter(simulated_seconds_total, benchmark::Counter::kIsRate);
    st.counters["evals_per_sim"] = simulations_total > 0 ? evaluations_total / simulations_total : 0;
}

void registerSimulate();
void registerBare();
void registerScore();
void registerRun();
void registerDiagnose();  // Calibrate/ and Diagnose/biosid-lateral-hnp

}  // namespace neckval::bench
