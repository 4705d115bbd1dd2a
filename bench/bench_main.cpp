// neckval_bench: Google Benchmark suite (bench/README.md). Benchmarks are
// registered per case folder at start-up, so a new case gets its
// Simulate/ and Score/ benchmarks without code.
#include <filesystem>
#include <iostream>
#include <map>

#include "bench_common.h"
#include "cli/simbody_guard.h"
#include "io/spec_io.h"

namespace fs = std::filesystem;

namespace neckval::bench {

const std::vector<CaseSpec>& allCases() {
    static const std::vector<CaseSpec> cases = [] {
        std::map<std::string, CaseSpec> byId;
        const fs::path root = fs::path(NECKVAL_SOURCE_DIR) / "cases";
        for (const auto& e : fs::directory_iterator(root)) {
            if (!e.is_directory() || !fs::exists(e.path() / "case.toml")) continue;
            try {
                CaseSpec cs = loadCase(e.path().string());
                byId.emplace(cs.id, std::move(cs));
            } catch (const std::exception& ex) {
                std::cerr << "neckval_bench: skipping " << e.path().string() << ": " << ex.what() << "\n";
            }
        }
        std::vector<CaseSpec> out;
        for (auto& [id, cs] : byId) out.push_back(std::move(cs));
        return out;
    }();
    return cases;
}

const CaseSpec* findCase(const std::string& id) {
    for (const auto& c : allCases())
        if (c.id == id) return &c;
    return nullptr;
}

}  // namespace neckval::bench

int main(int argc, char** argv) {
    if (const std::string problem = neckval::checkSimbodyBuild(); !problem.empty()) {
        std::cerr << "neckval_bench: error: " << problem << "\n";
        return 1;
    }
    // Which Simbody this is, in every output (bench/side_by_side.py reads it).
    benchmark::AddCustomContext("simbody", neckval::kSimbodyHeadersNdebug ? "release" : "checked");
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    using namespace neckval::bench;
    registerSimulate();
    registerBare();
    registerScore();
    registerRun();
    registerDiagnose();  // Calibrate/ and Diagnose/biosid-lateral-hnp
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
