// neckval_prof CASE_DIR [N] [VARIANT] [INTEGRATOR] [ACCURACY] [OUT.csv]: simulates a case N times (default 1)
// on one model and prints the stats; a fixed workload for callgrind/perf
// (bench/README.md), without Google Benchmark's iteration control.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli/simbody_guard.h"
#include "io/csv.h"
#include "io/spec_io.h"
#include "model/builder.h"
#include "sim/simulate.h"

int main(int argc, char** argv) {
    using namespace neckval;
    if (const std::string problem = checkSimbodyBuild(); !problem.empty()) {
        std::fprintf(stderr, "neckval_prof: error: %s\n", problem.c_str());
        return 1;
    }
    if (argc < 2) {
        std::fprintf(stderr, "usage: neckval_prof CASE_DIR [N] [VARIANT]\n");
        return 2;
    }
    CaseSpec cs = loadCase(argv[1]);
    if (argc > 4) cs.sim.integrator = argv[4];
    if (argc > 5) cs.sim.accuracy = std::atof(argv[5]);
    const int n = argc > 2 ? std::atoi(argv[2]) : 1;
    const std::string v = argc > 3 && std::string(argv[3]) != "-" ? argv[3] : cs.default_variant;
    SimbodyModel model(cs.modelFor(v), loadDrive(cs));
    SimulationStats st;
    double total = 0;
    Series s;
    for (int i = 0; i < n; ++i) {
        s = simulate(model, cs.sim, cs.channels, &st);
        total += st.wall_seconds;
    }
    std::printf("%s [%s] %s %g: %d run(s), %d steps, %d evaluations + %d for the output, %.3f ms per run\n",
                cs.id.c_str(), v.c_str(), cs.sim.integrator.c_str(), cs.sim.accuracy, n, st.steps, st.evaluations,
                st.output_evaluations, 1e3 * total / n);
    if (argc > 6) {
        std::vector<CsvOutColumn> cols;
        cols.push_back({"time", "s", &s.t});
        for (const auto& c : s.channels) cols.push_back({c.name, c.si_unit, &c.values});
        writeCsvAtomic(argv[6], {"neckval_prof " + cs.id}, cols);
    }
    return 0;
}
