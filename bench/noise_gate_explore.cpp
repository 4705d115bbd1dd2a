// neckval_noise_gate_explore [--seeds N] [--first S] [--verbose]
// Issue 15, the noise gate of checkUnexplained (src/diagnose/diagnose.h),
// measured on the nominal model's residual of the truth draws without any
// fit: the effect-free truth (seed 003's equations by their own RK4)
// stands for the nominal model (the two agree to 0.004 deg,
// test_truth_draws), filtered at the reference's declared CFC as a trial
// is, both read on the fit grid (0.5 ms over 0-200 ms, makeFitTarget's).
// Draw (seed s, mechanism m) is measured with the "lab" noise model. So
// the rule's statistics are seen on hundreds of draws in seconds; what a
// recalibration or an effect would have explained is not (that is
// neckval_truth_bench's job: this says what the rule does once a draw
// reaches "none" before the check).
// Prints per mechanism: how many draws Ljung-Box alone calls structured
// (the old rule: not white in both channels), how many of those have a
// structured part at or above the 2 % floor smoothed over 10, 20 and 40
// ms, a peak of kPeakOverNoise robust sd, and the rule as built
// (checkUnexplained: unexplained); and how many draws Ljung-Box calls white
// have that peak (what the peak test would add if it did not wait for
// Ljung-Box); --verbose prints each draw's channels.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "diagnose/diagnose.h"
#include "io/spec_io.h"
#include "signal/cfc.h"
#include "signal/resample.h"
#include "truth/biosid_truth.h"
#include "truth/draw.h"
#include "truth/measure.h"

using namespace neckval;
using namespace neckval::truth;

int main(int argc, char** argv) {
    int seeds = 100, first = 1;
    bool verbose = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--seeds" && i + 1 < argc) seeds = std::stoi(argv[++i]);
        else if (a == "--first" && i + 1 < argc) first = std::stoi(argv[++i]);
        else if (a == "--verbose") verbose = true;
        else {
            std::fprintf(stderr, "neckval_noise_gate_explore: unknown option %s (see the head of bench/noise_gate_explore.cpp)\n", a.c_str());
            return 2;
        }
    }
    const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/biosid-lateral-hnp");
    const BaseDrive drive = loadDrive(cs);
    const Trace nominal = solveBiosid(drive, {"none", "none", "none", {}, ""});
    std::vector<std::string> mechs = {"none"};
    for (const auto& k : {"out_of_catalog", "parameter_only"})
        for (const auto& m : listMechanisms(k)) mechs.push_back(m);
    FitTarget T;
    T.output_dt = 0.5e-3;
    for (int k = 0; k <= 400; ++k) T.t.push_back(k * T.output_dt);
    T.channels = {"hp_rotation", "hn_moment"};
    T.weight = {1, 1};
    const std::vector<double> input(T.t.size(), 0.0);
    const double windows[] = {0.010, 0.020, 0.040};
    struct Count {
        int n = 0, lb = 0, floor[3] = {0, 0, 0}, peak = 0, rule = 0, whitePeak = 0;
        double peakMin = INFINITY, peakMax = 0;  // the larger of the two channels' peaks, over the draws
    };
    std::map<std::string, Count> count;
    if (verbose) std::printf("seed mechanism              cfc corr_ms snr   chan  rms     white  S10    S20    S40    peak_sd\n");
    for (int s = first; s < first + seeds; ++s)
        for (size_t mi = 0; mi < mechs.size(); ++mi) {
            std::seed_seq seq{static_cast<unsigned long>(s), static_cast<unsigned long>(mi), 15ul};
            std::mt19937_64 g(seq);
            const Draw d = drawBiosid(drive, mechs[mi], g, nominal);
            const NoiseModel nm = drawNoise("lab", g);
            const Reference ref = measure(d.clean.t, {{"hp_rotation", d.clean.hp}, {"hn_moment", d.clean.hn}}, nm, g);
            DiagnosisResult R;
            R.verdict = "none";
            R.min_change = cs.diagnosis.min_change;
            T.scale.clear();
            std::vector<std::vector<double>> res;
            double obj = 0;
            bool floorW[3] = {false, false, false};
            for (size_t c = 0; c < 2; ++c) {
                const std::vector<double>& y0 = c == 0 ? nominal.hp : nominal.hn;
                const auto sim = interpLinear(nominal.t, nm.cfc > 0 ? filterCfc(y0, nominal.t[1] - nominal.t[0], nm.cfc) : y0, T.t);
                const auto refg = interpLinear(ref.t, ref.channels[c].second, T.t);
                double ss = 0;
                for (double v : refg) ss += v * v;
                T.scale.push_back(std::sqrt(ss / static_cast<double>(refg.size())));
                std::vector<double> r(T.t.size());
                double rr = 0;
                for (size_t k = 0; k < r.size(); ++k) {
                    r[k] = sim[k] - refg[k];
                    rr += r[k] * r[k];
                }
                obj += rr / static_cast<double>(r.size()) / (T.scale[c] * T.scale[c]) / 2;
                res.push_back(r);
            }
            for (size_t c = 0; c < 2; ++c) {
                R.residuals.push_back(testResidual(T, c, input, res[c], "nominal"));
                double sw[3];
                for (int w = 0; w < 3; ++w) {
                    sw[w] = calcStructuredPart(T.t, res[c], T.scale[c], windows[w]);
                    floorW[w] = floorW[w] || sw[w] >= R.min_change;
                }
                if (verbose)
                    std::printf("%4d %-22s %3d %5.2f %5.1f %-11s %6.4f %-5s %6.4f %6.4f %6.4f %6.2f\n", s, mechs[mi].c_str(), nm.cfc,
                                nm.corr_ms, nm.snr_db, T.channels[c].c_str(), std::sqrt(obj * 2), R.residuals.back().white ? "yes" : "no",
                                sw[0], sw[1], sw[2], R.residuals.back().peak_over_noise);
            }
            ModelCandidate nom, rec;
            nom.id = "nominal";
            rec.id = "recalibrate";
            nom.fit.best.objective = rec.fit.best.objective = obj;
            nom.fit.best.ok = rec.fit.best.ok = true;
            checkUnexplained(nom, rec, {}, R);
            Count& k = count[mechs[mi]];
            ++k.n;
            const double pk = std::max(R.residuals[0].peak_over_noise, R.residuals[1].peak_over_noise);
            k.peakMin = std::min(k.peakMin, pk);
            k.peakMax = std::max(k.peakMax, pk);
            bool peak = false;
            for (const auto& rs : R.residuals) peak = peak || rs.peak_over_noise >= kPeakOverNoise;
            if (R.verdict_whiteness_only != "unexplained") {
                k.whitePeak += peak;  // what the peak test would add if it did not wait for Ljung-Box
                continue;
            }
            ++k.lb;
            for (int w = 0; w < 3; ++w) k.floor[w] += floorW[w];
            k.peak += peak;
            k.rule += R.verdict == "unexplained";
        }
    std::printf(
        "noise gate on the nominal residuals, truth seeds %d-%d, lab noise (draws Ljung-Box alone calls structured;\n"
        "of those: a structured part >= %.0f %% smoothed over 10 / 20 / 40 ms, a peak >= %.0f robust sd, the rule as built\n"
        "(%.0f ms or the peak)); last column: draws Ljung-Box calls white whose peak reaches it\n",
        first, first + seeds - 1, 100 * cs.diagnosis.min_change, kPeakOverNoise, 1e3 * kStructureWindow);
    std::printf("%-22s %5s %9s %6s %6s %6s %6s %6s   peak sd over all draws (min, max)   white, peak\n", "mechanism", "draws",
                "Ljung-Box", "10 ms", "20 ms", "40 ms", "peak", "rule");
    for (const auto& [m, k] : count)
        std::printf("%-22s %5d %9d %6d %6d %6d %6d %6d   %4.1f, %4.1f                        %d\n", m.c_str(), k.n, k.lb, k.floor[0],
                    k.floor[1], k.floor[2], k.peak, k.rule, k.peakMin, k.peakMax, k.whitePeak);
    return 0;
}
