// neckval run (--all | CASE_DIR...) [--out DIR] [--jobs N] [--variant NAME]
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "cli/verbs.h"
#include "diagnose/diagnosis_page.h"
#include "io/interrupt.h"
#include "io/spec_io.h"
#include "pipeline/baseline.h"
#include "pipeline/run_case.h"
#include "pipeline/verdict.h"
#include "report/report_util.h"
#include "diagnose/diagnose.h"
#include "io/atomic_file.h"
#include "report/report.h"

namespace fs = std::filesystem;

namespace neckval {

// The cases folder: ./cases if it exists, else next to the source tree.
std::string findCasesDir() {
    if (fs::is_directory("cases")) return "cases";
#ifdef NECKVAL_SOURCE_DIR
    if (fs::is_directory(fs::path(NECKVAL_SOURCE_DIR) / "cases"))
        return (fs::path(NECKVAL_SOURCE_DIR) / "cases").string();
#endif
    throw std::runtime_error("no cases/ folder here; run from the repository root or name case folders");
}

std::vector<std::string> listCaseDirs(const std::string& root) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(root))
        if (e.is_directory() && fs::exists(e.path() / "case.toml")) out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

namespace {

// The case's regression status: its stored baseline against this run.
std::string checkRegression(const CaseResult& r, bool subset) {
    const fs::path exp = fs::path(r.spec.dir) / "expected.json";
    if (!fs::exists(exp)) return "no baseline";
    if (subset) return "not checked (one variant run)";
    try {
        const BaselineFiles files = readBaselineFiles(r.spec.dir);
        const nlohmann::json result = makeResultJson(r);
        const BaselineCheck c = checkBaseline({result, r}, files.expected, files.series);
        return c.pass ? fmt::format("pass ({} compared)", c.compared)
                      : fmt::format("FAIL ({} of {} compared)", c.failed, c.compared);
    } catch (const std::exception& e) {
        return std::string("not checked: ") + e.what();
    }
}

// The index's verdict table, on stderr: one line a variant. Returns the
// number of variants whose gating checks fail.
int printVerdicts(const std::vector<CaseResult>& results, const RunSummary& s) {
    int failing = 0;
    std::cerr << "neckval run: verdicts (gating checks must pass; calibration targets are met by construction)\n";
    for (const auto& f : s.failed_cases) std::cerr << fmt::format("  {:<24} FAILED to load\n", f.dir);
    for (const auto& r : results)
        for (const VariantResult* vp : report_detail::variantsDefaultFirst(r)) {  // as the pages list them
            const VariantResult& v = *vp;
            const Verdict d = calcVerdict(r, v);
            failing += d.status == "fail";
            std::cerr << fmt::format("  {:<24} {:<30} {:<20} {}\n", r.spec.id, report_detail::variantLabel(r.spec, v.variant),
                                     describeVerdictStatus(d.status), d.why);
        }
    return failing;
}

}  // namespace

void addRunVerb(CLI::App& app) {
    auto* cmd = app.add_subcommand("run",
                                   "Run cases (every variant), score them against their references and published "
                                   "requirements, and write DIR/<case>/result.json, plots, a page per case and DIR/index.html (verdicts first).");
    auto all = std::make_shared<bool>(false);
    auto dirs = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>("reports");
    auto jobs = std::make_shared<int>(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    auto variant = std::make_shared<std::string>();
    auto withDiagnosis = std::make_shared<bool>(false);
    cmd->add_flag("--all", *all, "run every case under cases/");
    cmd->add_option("CASE_DIR", *dirs, "case folders to run");
    cmd->add_option("--out", *out, "report folder (default: reports/)");
    cmd->add_option("--jobs,-j", *jobs, "worker threads (default: all cores)")->check(CLI::Range(1, 256));
    cmd->add_option("--variant", *variant, "run only this variant of each case");
    auto failOn = std::make_shared<std::string>("none");
    cmd->add_option("--fail-on", *failOn,
                    "exit non-zero when a variant fails its gating checks (gating); default none: a completed "
                    "run exits 0")
        ->check(CLI::IsMember({"none", "gating"}));
    cmd->add_flag("--diagnose", *withDiagnosis,
                  "also diagnose (quick) each case that has a reference time series, linked from the index "
                  "(minutes for the 3-D NBDL model)");
    auto params = std::make_shared<std::string>();
    cmd->add_option("--params", *params, "apply a parameter-set file (neckval calibrate) to every variant run");
    cmd->callback([=] {
        if (*all == !dirs->empty())
            throw std::invalid_argument("run: give --all or one or more CASE_DIRs (not both)");
        // SIGINT/SIGTERM from here on: the partial report is removed and the
        // previous one left intact (io/interrupt.h). Before any thread starts.
        const InterruptGuard interrupts(*out);
        if (fs::exists(*out) && !fs::is_directory(*out))
            throw std::runtime_error(reportDirPath(*out) +
                                     ": exists and is not a folder; expected a report folder for --out");
        const auto caseDirs = *all ? listCaseDirs(findCasesDir()) : *dirs;
        if (caseDirs.empty()) throw std::runtime_error("run: no case folders found");
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<CaseRequest> reqs;
        RunSummary summary;
        for (const auto& d : caseDirs) {
            // A case that cannot be loaded is reported as FAILED; the rest runs.
            // A folder named on the command line that is not a case stops the run.
            try {
                CaseRequest r{loadCase(d), {}};
                if (!variant->empty()) {
                    r.spec.variant(*variant);  // throws with the list if unknown
                    r.variants = {*variant};
                }
                reqs.push_back(std::move(r));
            } catch (const std::exception& e) {
                if (!*all || !variant->empty()) throw;
                summary.failed_cases.push_back({d, e.what()});
                std::cerr << "neckval run: case " << d << " FAILED to load: " << e.what() << "\n";
            }
            if (!params->empty() && !reqs.empty() && reqs.back().spec.dir == d) {
                CaseRequest& r = reqs.back();
                const auto names = r.variants.empty() ? listVariants(r.spec) : r.variants;
                const std::string v = applyParamsOption(r.spec, *params, names[0].empty() ? std::vector<std::string>{} : names);
                if (names[0].empty()) r.variants = {v};  // a case without variants runs the one made for the set
            }
        }
        if (reqs.empty()) throw std::runtime_error("run: no case could be loaded");
        std::cerr << "neckval run: " << reqs.size() << " case(s) on " << *jobs << " thread(s)\n";
        const auto results = runCases(reqs, *jobs, [](int done, int total, const CaseSpec& cs, const VariantResult& v) {
            const std::string what = v.driven_by_run.empty() ? v.variant : v.variant + " <" + v.driven_by_run + " input>";
            std::fprintf(stderr, "  [%2d/%2d] %-24s %-14s %s  %.2f s\n", done, total, cs.id.c_str(),
                         what.c_str(), v.ok ? "ok" : "FAILED", v.stats.wall_seconds);
            if (!v.ok) std::fprintf(stderr, "          %s\n", v.failure.c_str());
        });
        summary.jobs = *jobs;
        for (const auto& r : results) summary.regression[r.spec.id] = checkRegression(r, !variant->empty());
        int failed = 0;
        for (const auto& r : results)
            for (const auto& v : r.variants) failed += !v.ok;
        if (*withDiagnosis)
            summary.per_case = [jobsN = *jobs](const CaseResult& r, const std::string& caseDir) {
                const CaseSpec& cs = r.spec;
                bool compared = false;
                for (const auto& c : cs.channels) compared |= c.compare;
                if (!r.has_reference || !compared) return;
                // The variant that scores worst is the one worth diagnosing (not
                // a self-check: the reference's own variant has nothing to find).
                std::string worst = cs.default_variant;
                double worstR = HUGE_VAL;
                for (const auto& v : r.variants) {
                    const Verdict d = calcVerdict(r, v);
                    if (v.ok && d.scored && d.status != "self-check" && d.mean_r < worstR) {
                        worstR = d.mean_r;
                        worst = v.variant;
                    }
                }
                std::cerr << "  diagnosing " << cs.id << " [" << worst << ", the worst-scoring variant]\n";
                std::vector<std::pair<std::string, std::vector<double>>> chans;
                for (const auto& c : r.reference.columns) chans.push_back({c.name, c.values});
                DiagnoseOptions o;
                o.jobs = jobsN;
                o.windows = 0;
                o.quick = true;
                o.progress = [](const std::string& s) { std::cerr << "    " << s << "\n"; };
                const DiagnosisResult d = diagnose(cs, worst, r.reference.time(), chans, cs.reference.label, o);
                const std::string dir = (fs::path(caseDir) / "diagnosis").string();
                const nlohmann::json j = toJson(d, cs);
                fs::create_directories(dir);
                writeFileAtomic((fs::path(dir) / "diagnosis.json").string(), j.dump(2) + "\n");
                writeDiagnosisPage(d, cs, j, r.reference.time(), chans, dir);
                std::cerr << "  " << cs.id << ": " << d.verdict_text << "\n";
            };
        summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        try {
            writeReport(results, *out, summary, [](const std::string& line) { std::cerr << "  " << line << "\n"; });
        } catch (const Interrupted&) {
            awaitInterruptExit();  // the signal thread reports and exits
        }
        const fs::path target = reportDirPath(*out);
        const int gatesFailing = printVerdicts(results, summary);
        std::cerr << "neckval run: report in " << (target / "index.html").string() << " ("
                  << summary.wall_seconds << " s)\n";
        if (!summary.failed_cases.empty())
            throw std::runtime_error(std::to_string(summary.failed_cases.size()) +
                                     " case folder(s) could not be loaded; the others are in the report");
        if (failed) throw std::runtime_error(std::to_string(failed) + " simulation(s) failed; see the report");
        if (*failOn == "gating" && gatesFailing)
            throw std::runtime_error(std::to_string(gatesFailing) + " variant(s) fail gating checks (--fail-on gating)");
    });
}

}  // namespace neckval
