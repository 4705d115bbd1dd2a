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
#include "diagnose/diagnose.h"
#include "diagnose/effects.h"
#include "diagnose/synthesize.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/spec_io.h"
#include "io/units.h"
#include "report/report.h"
#include "score/iso18571.h"
#include "signal/resample.h"

namespace fs = std::filesystem;

namespace neckval {
namespace {

std::string esc(const std::string& s) {
    std::string o;
    for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
    return o;
}

}  // namespace

namespace {

// The best model's parameters as a user applies them: unit, meaning,
// interval, warnings where the fit is not physical (a bound hit, an
// interval through the no-effect value), how to apply it, and whether the
// residual it leaves is noise or still structured.
void writeApplyingSection(std::ostringstream& h, const nlohmann::json& j, const CaseSpec& cs) {
    const std::string best = j.value("best_model", std::string());
    const nlohmann::json* model = nullptr;
    for (const auto& c : j["ranked_models"])
        if (c["id"] == best) model = &c;
    h << "<h2>The result, and how to apply it</h2>\n";
    if (!model || (*model)["parameters"].empty()) {
        h << "<p>The best model (" << esc(best) << ") has no fitted parameters.</p>\n";
    } else {
        h << "<table><tr><th>parameter</th><th>value</th><th>95 % interval</th><th>unit</th><th>meaning</th>"
             "<th>warning</th></tr>\n";
        for (const auto& p : (*model)["parameters"]) {
            if (p["value"].is_null()) continue;
            std::string warn;
            if (p.value("at_bound", false))
                warn = "stopped at a bound of its range: the data want more; the value is a limit, not an estimate";
            if (p["se"].is_null()) warn += std::string(warn.empty() ? "" : "; ") + "no standard error (the fit could not "
                                                                                    "resolve it)";
            h << "<tr><td>" << esc(p["name"].get<std::string>()) << "</td><td>"
              << fmt::format("{:.4g}", p["value"].get<double>()) << "</td><td>"
              << (p["se"].is_null() ? std::string("&ndash;")
                                    : fmt::format("{:.4g} .. {:.4g}", p["ci95"][0].get<double>(), p["ci95"][1].get<double>()))
              << "</td><td>" << esc(p["unit"].get<std::string>()) << "</td><td>" << esc(p.value("meaning", std::string()))
              << "</td><td" << (warn.empty() ? ">" : " class=\"warn\">") << esc(warn) << "</td></tr>\n";
        }
        h << "</table>\n";
    }
    h << "<p>To apply: the free parameters (scale factors of the case's <code>[diagnosis.free]</code>) are fitted and "
         "stored by <code>neckval calibrate " << esc(cs.dir) << " --out PARAMS.toml</code> and applied with "
         "<code>--params PARAMS.toml</code> (or <code>--set NAME=VALUE</code> on each target parameter); an effect "
         "is a mechanism the model lacks: <code>neckval synthesize " << esc(cs.dir) << " --effect " << esc(best)
      << " --set ...</code> runs the model with it, and the model file needs it added to keep it.</p>\n";
    // The residual the best model leaves: white (noise) or structured.
    std::vector<std::string> structured;
    int white = 0, total = 0;
    for (const auto& s : j["residuals"])
        if (s["model"] == best) {
            ++total;
            if (s["white"].get<bool>()) ++white;
            else structured.push_back(s["channel"].get<std::string>());
        }
    if (total) {
        h << "<p><b>What is left:</b> after " << esc(best) << " the residual is white (Ljung-Box, 5 %) on " << white
          << " of " << total << " channel(s)";
        if (!structured.empty()) {
            h << "; still structured on ";
            for (size_t i = 0; i < structured.size(); ++i) h << (i ? ", " : "") << esc(structured[i]);
            h << ": something the candidates do not describe remains";
        }
        h << ".</p>\n";
    }
}

}  // namespace

void writeDiagnosisPage(const DiagnosisResult& r, const CaseSpec& cs, const nlohmann::json& j,
                        const std::vector<double>& ref_t,
                        const std::vector<std::pair<std::string, std::vector<double>>>& ref, const std::string& dir) {
    fs::create_directories(dir);
    std::ostringstream h;
    char b[512];
    h << "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>diagnosis " << esc(cs.id)
      << "</title><style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}table{border-collapse:collapse}"
         "td,th{border:1px solid #ccc;padding:3px 7px;font-size:0.9em}th{background:#f3f3f3}.v{font-size:1.2em;padding:8px;background:#e3f2fd}.warn{background:#fff3e0}"
         "img{width:520px;border:1px solid #ddd}</style></head><body>\n";
    h << "<h1>Diagnosis: " << esc(cs.title) << " [" << esc(r.variant) << "]</h1>\n";
    h << "<p>Reference: " << esc(r.reference_label) << ". Fit grid: " << r.target.t.size() << " samples every "
      << r.target.output_dt * 1e3 << " ms on " << r.target.channels.size() << " channel(s). " << r.evaluations
      << fmt::format(" simulations, {:.1f} s.</p>\n", r.wall_seconds);
    if (j.contains("parameter_set"))
        h << "<p>Parameter set <code>" << esc(j["parameter_set"]["file"].get<std::string>()) << "</code>, fitted on "
          << esc(j["parameter_set"]["fitted_on"].get<std::string>()) << ".</p>\n";
    // (snprintf's return value was streamed here once: "BIC weight 40.88".)
    h << "<p class=\"v\"><b>Verdict:</b> " << esc(r.verdict_text) << fmt::format(" (BIC weight {:.2f}", r.confidence)
      << "; threshold " << r.threshold << ": " << esc(r.threshold_source) << ")</p>\n";
    h << "<h2>Score before and after (ISO/TS 18571 R)</h2><table><tr><th>channel</th><th>nominal</th><th>" << esc(r.best_id)
      << "</th><th>gain</th></tr>";
    for (size_t i = 0; i < r.score_before.size(); ++i) {
        std::snprintf(b, sizeof b, "<tr><td>%s</td><td>%.3f</td><td>%.3f</td><td>%+.3f</td></tr>", r.score_before[i].first.c_str(),
                      r.score_before[i].second, r.score_after[i].second, r.score_after[i].second - r.score_before[i].second);
        h << b;
    }
    h << "</table>\n<h2>Ranked models</h2><table><tr><th>model</th><th>k</th><th>&Delta;BIC vs recalibrate</th><th>&Delta;AICc</th>"
         "<th>BIC weight</th><th>fitted parameters (95 % interval)</th><th>cause</th></tr>";
    for (const auto& c : j["ranked_models"]) {
        std::string ps;
        for (const auto& p : c["parameters"]) {
            if (p["value"].is_null()) continue;
            std::snprintf(b, sizeof b, "%s = %.4g", p["name"].get<std::string>().c_str(), p["value"].get<double>());
            ps += b;
            if (!p["se"].is_null()) {
                std::snprintf(b, sizeof b, " (%.4g .. %.4g)", p["ci95"][0].get<double>(), p["ci95"][1].get<double>());
                ps += b;
            }
            ps += " " + p["unit"].get<std::string>() + "<br>";
        }
        std::snprintf(b, sizeof b, "<tr><td>%s</td><td>%d</td><td>%.1f</td><td>%.1f</td><td>%.3f</td>",
                      c["id"].get<std::string>().c_str(), c["k"].get<int>(),
                      c["delta_bic_vs_recalibrate"].is_null() ? NAN : c["delta_bic_vs_recalibrate"].get<double>(),
                      c["delta_aicc_vs_recalibrate"].is_null() ? NAN : c["delta_aicc_vs_recalibrate"].get<double>(),
                      c["bic_weight"].is_null() ? NAN : c["bic_weight"].get<double>());
        h << b << "<td>" << ps << "</td><td>" << esc(c["cause"].get<std::string>()) << "</td></tr>\n";
    }
    h << "</table>\n";
    writeApplyingSection(h, j, cs);
    if (!r.skipped.empty()) {
        h << "<p><b>Causes that could not be tested here</b> (no catalog effect applies to this case): ";
        for (const auto& s : r.skipped) h << esc(s) << "; ";
        h << "</p>\n";
    }
    if (!j["mimicked_by_recalibration"].empty()) {
        h << "<p>Not fitted, because a recalibration reproduces them on the compared channels (the data cannot tell "
             "them apart; at each effect's typical size, the part of its change no refit of the free parameters "
             "absorbs): ";
        for (const auto& m : j["mimicked_by_recalibration"]) {
            std::snprintf(b, sizeof b, "%s (%.2g %% left); ", m["effect"].get<std::string>().c_str(),
                          100 * (m["unexplained_fraction"].is_null() ? NAN : m["unexplained_fraction"].get<double>()));
            h << b;
        }
        h << "</p>\n";
    }
    h << "<h2>Where the simulation is wrong</h2><table><tr><th>channel</th><th>model</th><th>residual RMS per phase</th>"
         "<th>white (Ljung-Box Q &lt; crit)</th><th>max corr. with input</th></tr>";
    for (const auto& s : j["residuals"]) {
        std::string ph;
        for (size_t i = 0; i < s["phase_rms"].size(); ++i) {
            std::snprintf(b, sizeof b, "%.0f-%.0f ms: %.3g; ", s["phase_edges_ms"][i].get<double>(),
                          s["phase_edges_ms"][i + 1].get<double>(), s["phase_rms"][i].get<double>());
            ph += b;
        }
        std::snprintf(b, sizeof b, "<tr><td>%s</td><td>%s</td><td>%s %s</td><td>%s (Q %.1f, crit %.1f)</td><td>%.2f at %.1f ms</td></tr>",
                      s["channel"].get<std::string>().c_str(), s["model"].get<std::string>().c_str(), ph.c_str(),
                      s["unit"].get<std::string>().c_str(), s["white"].get<bool>() ? "yes" : "no", s["ljung_box_q"].get<double>(),
                      s["ljung_box_crit_5pct"].get<double>(), s["max_xcorr_with_input"].get<double>(), s["xcorr_lag_ms"].get<double>());
        h << b;
    }
    h << "</table>\n";
    if (!r.windows.empty()) {
        h << "<h2>Free parameters re-estimated in windows</h2><table><tr><th>window [ms]</th>";
        for (const auto& c : r.candidates)
            if (c.id == "recalibrate")
                for (const auto& n : c.fit.names) h << "<th>" << esc(n) << "</th>";
        h << "</tr>";
        for (const auto& w : r.windows) {
            std::snprintf(b, sizeof b, "<tr><td>%.0f - %.0f</td>", w.t0 * 1e3, w.t1 * 1e3);
            h << b;
            for (size_t i = 0; i < w.x.size(); ++i) {
                std::snprintf(b, sizeof b, "<td>%.4g &plusmn; %.2g</td>", w.x[i], w.se[i]);
                h << b;
            }
            h << "</tr>";
        }
        std::snprintf(b, sizeof b, "</table><p>Constancy: chi-square %.1f against %.1f (5 %%): %s.", r.constancy_chi2,
                      r.constancy_crit, r.constant ? "constant" : "NOT constant");
        h << b;
        if (std::isfinite(r.window_breakpoint_ms)) {
            std::snprintf(b, sizeof b, " The windows depart from the first at %.1f ms.", r.window_breakpoint_ms);
            h << b;
        }
        if (std::isfinite(r.breakpoint_ms) && r.breakpoint_ms != r.window_breakpoint_ms) {
            std::snprintf(b, sizeof b, " The named effect's onset: %.1f ms.", r.breakpoint_ms);
            h << b;
        }
        h << "</p>\n";
    }
    h << "<h2>Before and after</h2><p>";
    for (const auto& name : r.target.channels) {
        const ChannelSpec* ch = nullptr;
        for (const auto& c : cs.channels)
            if (c.name == name) ch = &c;
        const double k = 1.0 / parseUnit(ch->unit).to_si;
        std::vector<double> a, bb, rt = ref_t, ry;
        for (double v : r.series_nominal.get(name).values) a.push_back(v * k);
        for (double v : r.series_best.get(name).values) bb.push_back(v * k);
        for (const auto& rc : ref)
            if (rc.first == name)
                for (double v : rc.second) ry.push_back(v * k);
        plotChannel(dir, name, cs.id + ": " + name + " before and after", name + " [" + ch->unit + "]", r.series_nominal.t,
                    {{"nominal", a}, {r.best_id, bb}}, &rt, &ry, r.reference_label, {});
        h << "<a href=\"" << esc(name) << ".png\"><img src=\"" << esc(name) << ".png\" alt=\"" << esc(name) << "\"></a>";
    }
    h << "</p><p><a href=\"diagnosis.json\">diagnosis.json</a></p></body></html>\n";
    writeFileAtomic((fs::path(dir) / "diagnosis.html").string(), h.str());
}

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
                        "gain on the runs left out")->check(CLI::Range(0, 1000));
        cmd->add_option("--reference", *refFile, "reference CSV (default: the case's reference)");
        cmd->add_option("--out", *out, "output folder (default: reports/diagnosis/<case>)");
        cmd->add_option("--effects", *effects, "only these effects")->delimiter(',');
        cmd->add_option("--bootstrap", *bootstrap, "parametric bootstrap replicates for the threshold (0: fixed)")->check(CLI::Range(0, 1000));
        cmd->add_option("--windows", *windows, "sliding windows for re-estimation (0: skip)")->check(CLI::Range(0, 20));
        cmd->add_flag("--quick", *quick, "fewer evaluations per fit");
        cmd->add_option("--jobs,-j", *jobs, "worker threads")->check(CLI::Range(1, 256));
        auto params = std::make_shared<std::string>();
        cmd->add_option("--params", *params, "apply a parameter-set file (neckval calibrate) to the variant first");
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
                    j["parameter_set"] = {{"file", vs.param_set->file}, {"fitted_on", vs.param_set->fitted_on},
                                          {"values", vs.param_set->values}, {"code_version", vs.param_set->code_version}};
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
                    std::vector<double> grid, a, b;
                    for (size_t k = 0; k < r.series_nominal.t.size(); ++k) {
                        const double t = r.series_nominal.t[k];
                        if (t < r.target.t.front() - 1e-12 || t > std::min(r.target.t.back(), run.time().back()) + 1e-12) continue;
                        grid.push_back(t);
                        a.push_back(r.series_nominal.get(name).values[k]);
                        b.push_back(r.series_best.get(name).values[k]);
                    }
                    const auto y = interpLinear(run.time(), run.column(name).values, grid);
                    const double ra = calcIso18571(grid, y, a).total, rb = calcIso18571(grid, y, b).total;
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
            fs::create_directories(dir);
            writeFileAtomic((fs::path(dir) / "diagnosis.json").string(), j.dump(2) + "\n");
            writeDiagnosisPage(r, cs, j, ref.time(), chans, dir);
            std::cout << cs.id << " [" << v << "]: " << r.verdict_text << "\n";
            for (size_t i = 0; i < r.score_before.size(); ++i)
                std::printf("  %-22s ISO 18571 R %.3f -> %.3f (gain %+.3f)\n", r.score_before[i].first.c_str(),
                            r.score_before[i].second, r.score_after[i].second, r.score_after[i].second - r.score_before[i].second);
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
                        "compares none: head_accel_z for L7)")->delimiter(',');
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
