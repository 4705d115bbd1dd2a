// neckval diagnose | synthesize | effects
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli/verbs.h"
#include "diagnose/check_case.h"
#include "diagnose/diagnosis_page.h"
#include "diagnose/diagnose.h"
#include "diagnose/effects.h"
#include "diagnose/synthesize.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/spec_io.h"
#include "io/units.h"
#include "report/report.h"
#include "pipeline/run_case.h"
#include "score/compare.h"
#include "score/iso18571.h"
#include "signal/resample.h"

namespace fs = std::filesystem;

namespace neckval {

void addDiagnoseVerbs(CLI::App& app) {
    {
        auto* cmd = app.add_subcommand("effects", "List the effect catalog: the model extensions the diagnosis tries.");
        auto caseDir = std::make_shared<std::string>();
        cmd->add_option("CASE_DIR", *caseDir, "also say which effects apply to this case, with their parameters");
        cmd->callback([=] {
            std::unique_ptr<CaseSpec> cs;
            if (!caseDir->empty()) cs = std::make_unique<CaseSpec>(loadCase(*caseDir));
            for (const auto& e : getEffectCatalog()) {
                std::cout << e.id << ": " << e.title << "\n    cause: " << e.cause << "\n    needs: " << e.needs << "\n";
                if (cs) {
                    std::string why;
                    const auto ps = findEffectParams(e.id, *cs, cs->modelFor(cs->default_variant), &why);
                    if (!why.empty()) std::cout << "    not applicable to " << cs->id << ": " << why << "\n";
                    else
                        for (const auto& p : ps)
                            std::cout << "    " << p.name << " [" << p.unit << "] " << p.lo << " .. " << p.hi << ": " << p.meaning << "\n";
                }
            }
        });
    }
    {
        auto* cmd = app.add_subcommand("diagnose",
                                       "Diagnose a case: fit the free parameters and every applicable effect, rank them (AICc/BIC with an "
                                       "effective sample size), name the likely cause, and write DIR/diagnosis.json and diagnosis.html.");
        auto caseDir = std::make_shared<std::string>();
        auto variant = std::make_shared<std::string>();
        auto refFile = std::make_shared<std::string>();
        auto out = std::make_shared<std::string>();
        auto effects = std::make_shared<std::vector<std::string>>();
        auto bootstrap = std::make_shared<int>(0);
        auto windows = std::make_shared<int>(4);
        auto quick = std::make_shared<bool>(false);
        auto jobs = std::make_shared<int>(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
        auto fitRuns = std::make_shared<int>(0);
        cmd->add_option("CASE_DIR", *caseDir, "case folder")->required();
        cmd->add_option("--variant", *variant, "variant (default: the case's default)");
        cmd->add_option("--fit-runs", *fitRuns,
                        "cases with several measured runs: fit on the mean of the first K runs only and report the "
                        "gain on the runs left out")
            ->check(CLI::Range(0, 1000));
        cmd->add_option("--reference", *refFile, "reference CSV (default: the case's reference)");
        cmd->add_option("--out", *out, "output folder (default: reports/diagnosis/<case>)");
        cmd->add_option("--effects", *effects, "only these effects")->delimiter(',');
        cmd->add_option("--bootstrap", *bootstrap, "parametric bootstrap replicates for the threshold (0: fixed)")->check(CLI::Range(0, 1000));
        cmd->add_option("--windows", *windows, "sliding windows for re-estimation (0: skip)")->check(CLI::Range(0, 20));
        cmd->add_flag("--quick", *quick, "fewer evaluations per fit");
        cmd->add_option("--jobs,-j", *jobs, "worker threads")->check(CLI::Range(1, 256));
        auto params = std::make_shared<std::string>();
        cmd->add_option("--params", *params, "apply a parameter-set file (neckval calibrate) to the variant first");
        auto checkCases = std::make_shared<std::vector<std::string>>();
        cmd->add_option("--check-case", *checkCases,
                        "apply the chosen model unchanged to these cases (same variant, same parameters; e.g. another "
                        "severity) and score it there before and after: data the fit did not see");
        cmd->callback([=] {
            CaseSpec cs = loadCase(*caseDir);
            const std::string v =
                applyParamsOption(cs, *params, variant->empty() ? std::vector<std::string>{} : std::vector<std::string>{*variant});
            std::string path = *refFile;
            if (path.empty()) {
                if (cs.reference.file.empty())
                    throw std::invalid_argument(cs.path + ": the case has no reference time series to diagnose against; give --reference FILE.csv");
                path = (fs::path(cs.dir) / cs.reference.file).string();
            }
            CsvTable ref = readCsv(path);
            std::vector<CsvTable> heldOut;
            std::string label = path;
            if (*fitRuns > 0) {
                // Fit on the mean of the first K runs (on the first run's time
                // grid), keep the others for the held-out check.
                if (cs.reference.runs.size() < static_cast<size_t>(*fitRuns) + 1)
                    throw std::invalid_argument("--fit-runs " + std::to_string(*fitRuns) + ": " + cs.path + " has " +
                                                std::to_string(cs.reference.runs.size()) + " runs; need at least one more to hold out");
                std::vector<CsvTable> runs;
                for (const auto& f : cs.reference.runs) runs.push_back(readCsv((fs::path(cs.dir) / f).string()));
                CsvTable mean = runs.front();
                for (auto& col : mean.columns) {
                    if (&col == &mean.columns.front()) continue;
                    for (size_t k = 0; k < col.values.size(); ++k) {
                        double sum = 0;
                        for (int r = 0; r < *fitRuns; ++r) {
                            const auto& rt = runs[static_cast<size_t>(r)];
                            sum += interpLinear(rt.time(), rt.column(col.name).values, {mean.time()[k]})[0];
                        }
                        col.values[k] = sum / *fitRuns;
                    }
                }
                ref = mean;
                label = "mean of the first " + std::to_string(*fitRuns) + " runs (the other " +
                        std::to_string(runs.size() - static_cast<size_t>(*fitRuns)) + " held out)";
                heldOut.assign(runs.begin() + *fitRuns, runs.end());
            }
            std::vector<std::pair<std::string, std::vector<double>>> chans;
            for (const auto& c : ref.columns) chans.push_back({c.name, c.values});
            DiagnoseOptions o;
            o.jobs = *jobs;
            o.effects = *effects;
            o.bootstrap = *bootstrap;
            o.windows = *windows;
            o.quick = *quick;
            const auto t0 = std::chrono::steady_clock::now();
            o.progress = [t0](const std::string& s) {
                std::fprintf(stderr, "  [%6.1f s] %s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), s.c_str());
            };
            std::cerr << "neckval diagnose " << cs.id << " [" << v << "] against " << path << "\n";
            if (*fitRuns == 0 && refFile->empty()) label = cs.reference.label;
            const DiagnosisResult r = diagnose(cs, v, ref.time(), chans, label, o);
            const std::string dir = out->empty() ? (fs::path("reports") / "diagnosis" / cs.id).string() : *out;
            nlohmann::json j = toJson(r, cs);
            for (const auto& vs : cs.variants)
                if (vs.name == v && vs.param_set)
                    j["parameter_set"] = {{"file", vs.param_set->file}, {"fitted_on", vs.param_set->fitted_on}, {"values", vs.param_set->values}, {"code_version", vs.param_set->code_version}};
            // Held-out runs: ISO 18571 of the nominal and the chosen model on
            // runs the fit did not see.
            nlohmann::json ho = nlohmann::json::array();
            for (size_t h = 0; h < heldOut.size(); ++h) {
                const CsvTable& run = heldOut[h];
                nlohmann::json e = {{"run", cs.reference.runs[static_cast<size_t>(*fitRuns) + h]}};
                double before = 0, after = 0;
                int n = 0;
                for (const auto& name : r.target.channels) {
                    if (!run.has(name)) continue;
                    // Scored as the run scores (pipeline/run_case.h scoreSeriesChannel).
                    const double t1 = std::min(r.target.t.back(), run.time().back());
                    const auto scoreOf = [&](const Series& s) {
                        return scoreSeriesChannel(cs, s, name, run.time(), run.column(name).values, r.target.t.front(), t1)
                            .iso.total;
                    };
                    const double ra = scoreOf(r.series_nominal), rb = scoreOf(r.series_best);
                    e["channels"][name] = {{"before", ra}, {"after", rb}};
                    before += ra;
                    after += rb;
                    ++n;
                }
                e["mean_before"] = n ? before / n : 0;
                e["mean_after"] = n ? after / n : 0;
                e["gain"] = n ? (after - before) / n : 0;
                std::printf("  held-out %-28s mean ISO 18571 R %.3f -> %.3f (gain %+.3f)\n",
                            cs.reference.runs[static_cast<size_t>(*fitRuns) + h].c_str(), e["mean_before"].get<double>(),
                            e["mean_after"].get<double>(), e["gain"].get<double>());
                ho.push_back(e);
            }
            j["held_out"] = ho;
            for (const auto& checkDir : *checkCases) {
                const CaseSpec other = loadCase(checkDir);
                const CaseCheck cc = checkOnCase(r, other, v);
                nlohmann::json e = {{"case", cc.case_id}, {"variant", cc.variant}, {"model", cc.model}, {"mean_before", cc.mean_before}, {"mean_after", cc.mean_after}, {"gain", cc.mean_after - cc.mean_before}, {"runs", cc.runs}};
                if (cc.runs) e["runs_mean_before"] = cc.runs_mean_before, e["runs_mean_after"] = cc.runs_mean_after;
                for (const auto& c : cc.channels) {
                    e["channels"][c.channel] = {{"before", c.before}, {"after", c.after}};
                    if (cc.runs) e["channels"][c.channel]["runs_before"] = c.runs_before, e["channels"][c.channel]["runs_after"] = c.runs_after;
                }
                std::printf("  checked on %-22s [%s] mean ISO 18571 R %.3f -> %.3f (gain %+.3f)%s\n", cc.case_id.c_str(),
                            cc.variant.c_str(), cc.mean_before, cc.mean_after, cc.mean_after - cc.mean_before,
                            cc.runs ? fmt::format("; against its {} runs {:.3f} -> {:.3f}", cc.runs, cc.runs_mean_before,
                                                  cc.runs_mean_after)
                                          .c_str()
                                    : "");
                j["checked_cases"].push_back(e);
            }
            fs::create_directories(dir);
            writeFileAtomic((fs::path(dir) / "diagnosis.json").string(), j.dump(2) + "\n");
            writeDiagnosisPage(r, cs, j, ref.time(), chans, dir);
            std::cout << cs.id << " [" << v << "]: " << r.verdict_text << "\n";
            for (size_t i = 0; i < r.score_before.size(); ++i)
                std::printf("  %-22s ISO 18571 R %.3f -> %.3f (gain %+.3f)\n", r.score_before[i].first.c_str(),
                            r.score_before[i].second, r.score_after[i].second, r.score_after[i].second - r.score_before[i].second);
            std::printf("  %-34s %11s %12s %8s\n", "step", "simulations", "derivatives", "wall s");
            for (const auto& st : r.steps)
                std::printf("  %-34s %11d %12ld %8.1f\n", st.step.c_str(), st.simulations, st.integrator_evaluations, st.wall_seconds);
            std::printf("  %-34s %11d %12ld %8.1f\n", "all", r.evaluations, r.integrator_evaluations, r.wall_seconds);
            std::cout << "  report: " << (fs::path(dir) / "diagnosis.html").string() << "\n";
        });
    }
    {
        auto* cmd = app.add_subcommand("synthesize",
                                       "Write a copy of a case whose reference is the model's response with a hidden effect, noise and the "
                                       "case's filter (for testing the diagnosis); the truth goes to OUT/truth.json.");
        auto caseDir = std::make_shared<std::string>();
        auto effect = std::make_shared<std::string>("none");
        auto sets = std::make_shared<std::vector<std::string>>();
        auto seed = std::make_shared<unsigned long>(1);
        auto snr = std::make_shared<double>(30);
        auto variant = std::make_shared<std::string>();
        auto out = std::make_shared<std::string>();
        cmd->add_option("CASE_DIR", *caseDir, "case folder")->required();
        cmd->add_option("--effect", *effect, "effect id (see `neckval effects`), or none");
        cmd->add_option("--set", *sets, "effect parameter NAME=VALUE (in the unit `neckval effects CASE` lists)");
        cmd->add_option("--seed", *seed, "noise seed");
        cmd->add_option("--noise-db", *snr, "signal-to-noise ratio in dB (0: no noise)");
        cmd->add_option("--variant", *variant, "variant (default: the case's default)");
        cmd->add_option("--out", *out, "output case folder")->required();
        auto compare = std::make_shared<std::vector<std::string>>();
        cmd->add_option("--compare", *compare,
                        "also compare these channels in the copy (a case without a reference time series, e.g. VDT, "
                        "compares none: head_accel_z for L7)")
            ->delimiter(',');
        cmd->callback([=] {
            const CaseSpec cs = loadCase(*caseDir);
            SynthesizeRequest rq;
            rq.compare = *compare;
            rq.effect = *effect;
            rq.variant = variant->empty() ? cs.default_variant : *variant;
            rq.seed = *seed;
            rq.noise_db = *snr;
            for (const auto& s : *sets) {
                const auto eq = s.find('=');
                char* end = nullptr;
                const double x = eq == std::string::npos ? NAN : std::strtod(s.c_str() + eq + 1, &end);
                if (eq == std::string::npos || !std::isfinite(x) || end == s.c_str() + eq + 1)
                    throw std::invalid_argument("--set '" + s + "': expected NAME=NUMBER");
                rq.set.push_back({s.substr(0, eq), x});
            }
            const SynthesizeResult r = synthesizeCase(cs, rq, *out);
            std::cout << "synthetic case " << r.case_dir << " (response RMS change " << r.rms_change * 100 << " %)\n";
        });
    }
}

}  // namespace neckval
