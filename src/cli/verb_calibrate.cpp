// neckval calibrate CASE_DIR... [--runs R1,R2] [--variant NAME] --out PARAMS.toml
// and the --params FILE option of run, simulate and diagnose.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli/verbs.h"
#include "diagnose/calibration.h"
#include "io/param_set.h"
#include "io/spec_io.h"
#include "io/version.h"


namespace fs = std::filesystem;

namespace neckval {

std::string applyParamsOption(CaseSpec& cs, const std::string& file, const std::vector<std::string>& variants) {
    if (file.empty()) return variants.empty() ? cs.default_variant : variants.front();
    const ParamSet ps = readParamSet(file);
    std::string last;
    for (const auto& v : variants) last = applyParamSet(cs, v, ps);
    if (variants.empty()) last = applyParamSet(cs, cs.default_variant, ps);
    return last;
}

void addCalibrateVerb(CLI::App& app) {
    auto* cmd = app.add_subcommand("calibrate",
                                   "Fit the cases' declared free parameters ([[diagnosis.free]]) to one or more cases jointly, each driven by its "
                                   "own input and compared with its own reference (or the mean of --runs), and write a parameter-set file "
                                   "(apply it with --params or a variant's params = \"FILE\").");
    auto dirs = std::make_shared<std::vector<std::string>>();
    auto runs = std::make_shared<std::vector<std::string>>();
    auto variant = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto name = std::make_shared<std::string>();
    auto quick = std::make_shared<bool>(false);
    constexpr int kDefaultCma = 12, kDefaultPolish = 60;
    auto cma = std::make_shared<int>(kDefaultCma);
    auto polish = std::make_shared<int>(kDefaultPolish);
    auto jobs = std::make_shared<int>(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    cmd->add_option("CASE_DIR", *dirs, "case folders fitted together")->required();
    cmd->add_option("--runs", *runs,
                    "fit on these measured runs only (file names without .csv, e.g. LX1635,LX1636); "
                    "the others are scored as held out")
        ->delimiter(',');
    cmd->add_option("--variant", *variant, "variant whose model is calibrated (default: each case's default)");
    auto channels = std::make_shared<std::vector<std::string>>();
    cmd->add_option("--channels", *channels,
                    "fit on these compared channels only (e.g. head_accel_x,head_rot_y); every compared channel is "
                    "still scored after the fit")
        ->delimiter(',');
    auto interval = std::make_shared<std::vector<double>>();
    cmd->add_option("--interval", *interval,
                    "fit on START,END [ms] only, inside each case's scoring interval (e.g. 0,120: the part a "
                    "comparison scores); the scores after the fit are on the whole scoring interval")
        ->delimiter(',')
        ->expected(2);
    cmd->add_option("--out", *out, "parameter-set file to write (TOML)")->required();
    cmd->add_option("--name", *name, "the set's name (default: the file name)");
    auto start = std::make_shared<std::string>();
    cmd->add_option("--start", *start,
                    "start the fit from this parameter-set file's values (free parameters of the same name; "
                    "the others at their nominal values)");
    auto only = std::make_shared<std::vector<std::string>>();
    cmd->add_option("--free", *only,
                    "fit only these free parameters (names of the case's [[diagnosis.free]] or the variant's own); "
                    "the others keep their nominal values")
        ->delimiter(',');
    cmd->add_flag("--quick", *quick, "fewer evaluations (tests): 4 CMA-ES iterations, 25 BOBYQA evaluations");
    cmd->add_option("--cma-iterations", *cma, "CMA-ES iterations (global stage)")->check(CLI::Range(0, 1000));
    cmd->add_option("--polish-evals", *polish, "BOBYQA evaluations (local polish)")->check(CLI::Range(1, 100000));
    cmd->add_option("--jobs,-j", *jobs, "worker threads (cases side by side)")->check(CLI::Range(1, 256));
    cmd->callback([=] {
        // Refuse an unwritable --out before minutes of fitting.
        const fs::path dir = fs::path(*out).parent_path();
        std::error_code ec;
        if (!dir.empty() && !fs::is_directory(dir, ec))
            throw std::runtime_error(*out + ": cannot write: folder '" + dir.string() + "' does not exist; expected an existing, writable folder");
        std::vector<CalibrationCase> cases;
        std::vector<double> interval_s;
        for (double v : *interval) interval_s.push_back(v * 1e-3);  // ms at the command line, s inside
        for (const auto& d : *dirs) cases.push_back({d, *variant, *runs, *channels, interval_s});
        CalibrationOptions o;
        o.name = name->empty() ? fs::path(*out).stem().string() : *name;
        o.code_version = versionString() + " git " + gitCommit();  // the commit this binary was built from
        o.command = "neckval calibrate";
        for (const auto& d : *dirs) o.command += " " + d;
        if (!runs->empty()) {
            o.command += " --runs ";
            for (size_t i = 0; i < runs->size(); ++i) o.command += (i ? "," : "") + (*runs)[i];
        }
        if (!variant->empty()) o.command += " --variant " + *variant;
        if (!channels->empty()) {
            o.command += " --channels ";
            for (size_t i = 0; i < channels->size(); ++i) o.command += (i ? "," : "") + (*channels)[i];
        }
        o.cma_iterations = *quick ? 4 : *cma;
        o.polish_evals = *quick ? 25 : *polish;
        if (*quick) o.command += " --quick";
        // The budgets change the result: a set's command must reproduce it.
        if (!*quick && *cma != kDefaultCma) o.command += fmt::format(" --cma-iterations {}", *cma);
        if (!*quick && *polish != kDefaultPolish) o.command += fmt::format(" --polish-evals {}", *polish);
        o.jobs = *jobs;
        o.start_file = *start;
        o.only_free = *only;
        if (!only->empty()) {
            o.command += " --free ";
            for (size_t i = 0; i < only->size(); ++i) o.command += (i ? "," : "") + (*only)[i];
        }
        if (!start->empty()) o.command += " --start " + *start;
        if (!interval->empty()) o.command += fmt::format(" --interval {:g},{:g}", (*interval)[0], (*interval)[1]);
        const auto t0 = std::chrono::steady_clock::now();
        o.progress = [t0](const std::string& s) {
            std::fprintf(stderr, "  [%6.1f s] %s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), s.c_str());
        };
        const ParamSet ps = calibrateCases(cases, o);
        writeParamSetAtomic(ps, *out);
        std::printf("parameter set %s (model %s), fitted on %s\n", out->c_str(), ps.model.c_str(),
                    ps.fittedOn().c_str());
        std::printf("  objective %.5g -> %.5g (%d simulations)\n", ps.objective_before, ps.objective_after, ps.simulations);
        for (const auto& f : ps.free)
            std::printf("  %-26s %.5g +/- %.2g %s  [%g, %g]\n", f.name.c_str(), f.value, f.se, f.unit.c_str(), f.lo, f.hi);
        for (const auto& s : ps.scores) {
            double a = 0, b = 0;
            for (size_t c = 0; c < s.channels.size(); ++c) a += s.seed[c], b += s.calibrated[c];
            const double k = s.channels.empty() ? 1.0 : static_cast<double>(s.channels.size());
            std::printf("  %-20s %-8s %-9s mean ISO 18571 R %.3f -> %.3f\n", s.case_id.c_str(), s.run.c_str(),
                        s.fitted ? "fitted" : "held out", a / k, b / k);
        }
    });
}

}  // namespace neckval
