// Independent truth for the diagnosis (issue 15): the generator in
// tests/common/truth (seed 003's equations by their own RK4, each mechanism
// written from its physical definition; no Simbody, no diagnose/ code), its
// measurement model, and a small CI subset of the bench's draws.
//
// How each truth differs from the fitted model: all are integrated by
// fixed-step RK4 (h = 10 us) instead of Simbody's rk-merson at accuracy
// 1e-5; an added head mass is a second particle in the equations, not a
// recombined mass/centre/inertia; hysteresis keeps its anchor per 10 us
// step, not per Simbody step (both hysteresis forms, the linear-slope one
// and the power-curve "hysteresis_smooth"); the out-of-catalog mechanisms (Coulomb friction,
// a stop on HN, v|v| damping on the pins, a head inertia change) have no
// catalog effect at all (truth/draw.cpp states each).
//
// The CI subset's seed is fixed (the suite is deterministic); another is
// tried with NECKVAL_TRUTH_SEED=S build/tests/diagnosis/test_truth_draws, and
// many with bench/truth_bench.cpp (--seed), which measures the rates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "io/spec_io.h"
#include "truth/biosid_truth.h"
#include "truth/draw.h"
#include "truth/measure.h"
#include "truth/trial.h"
#include "truth/util.h"
#include "truth/vdt_b9_truth.h"
#include "truth/vdt_truth.h"

namespace neckval::truth {
namespace {

constexpr double kDeg = M_PI / 180.0;

const CaseSpec& biosid() {
    static const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/biosid-lateral-hnp");
    return cs;
}

// Where the two paths mean the same physics they must agree (else a wrong
// verdict could be a generator bug): each same-form mechanism at a fixed
// mid-range size against the catalog's effect through Simbody. Bands:
// 0.2 deg and 2 % of the peak moment, twice the issue-2 acceptance of the
// effect-free model (0.1 deg, 1 %), for the time-varying parameters and
// the hysteresis anchor, which the two paths update on different steps.
TEST(IndependentTruth, SameFormMechanismsAgreeWithTheCatalog) {
    const BaseDrive drive = loadDrive(biosid());
    const std::vector<Mechanism> ms = {
        {"none", "none", "none", {}, ""},
        {"in_catalog", "stiffness_decay", "", {{"t0", 60}, {"ratio", 0.4}, {"tau", 10}}, ""},
        {"in_catalog", "damping_ramp", "", {{"factor", 4}, {"t0", 100}}, ""},
        {"in_catalog", "bilinear_stiffness", "", {{"ratio", 4}, {"break", 30}}, ""},
        {"in_catalog", "hysteresis", "", {{"ratio", 0.6}}, ""},
        {"in_catalog", "hysteresis_smooth", "", {{"ratio", 0.6}}, ""},
        {"in_catalog", "added_head_mass", "", {{"mass", 1.0}, {"dx", 20}}, ""},
        {"in_catalog", "time_offset", "", {{"dt", 4}}, ""},
        {"in_catalog", "upper_joint_compliance", "", {{"factor", 0.5}}, ""},
    };
    for (const auto& m : ms) {
        const Trace a = solveBiosid(drive, m), b = simulateCatalog(biosid(), drive, m);
        ASSERT_EQ(a.t.size(), b.t.size()) << m.id;
        const double dHp = maxAbsDiff(a.hp, b.hp), dHn = maxAbsDiff(a.hn, b.hn), pk = peakAbs(a.hn);
        std::printf("%-24s max |hp independent - catalog| = %.4f deg, |hn| = %.3f N m (%.3f %% of %.0f N m)\n",
                    m.id.c_str(), dHp / kDeg, dHn, 100 * dHn / pk, pk);
        EXPECT_LT(dHp, 0.2 * kDeg) << m.id;
        EXPECT_LT(dHn, 0.02 * pk) << m.id;
    }
    // The two hysteresis forms differ: the smooth truth is not the linear
    // form's at the same ratio 0.6, by more than the noise of 30 dB (3 %).
    const Mechanism smooth{"in_catalog", "hysteresis_smooth", "hysteresis_smooth", {{"ratio", 0.6}}, ""};
    const Mechanism lin{"in_catalog", "hysteresis", "hysteresis", {{"ratio", 0.6}}, ""};
    EXPECT_GT(calcRmsChange(solveBiosid(drive, smooth), simulateCatalog(biosid(), drive, lin)), 0.03);
}

// AR(1): the stationary sd is RMS 10^(-SNR/20) and the lag-1 correlation
// exp(-dt / corr). 20000 samples with corr = 2 ms at dt = 0.1 ms hold about
// 20000 (1 - phi) / (1 + phi) = 500 independent ones: sd to ~3 %, so a 10 %
// band; phi's standard error sqrt((1 - phi^2) / N) ~ 0.002, band 0.01.
TEST(IndependentTruth, Ar1NoiseHasTheDrawnLevelAndCorrelation) {
    const size_t n = 20001;
    std::vector<double> t(n), y(n, 1.0);
    for (size_t k = 0; k < n; ++k) t[k] = 1e-4 * static_cast<double>(k);
    NoiseModel nm;
    nm.snr_db = 20;
    nm.corr_ms = 2;
    std::mt19937_64 g(3);
    const Reference r = measure(t, {{"x", y}}, nm, g);
    const auto& x = r.channels[0].second;
    double m = 0, ss = 0, s1 = 0;
    for (double v : x) m += v / static_cast<double>(n);
    for (size_t k = 0; k < n; ++k) ss += (x[k] - m) * (x[k] - m);
    for (size_t k = 1; k < n; ++k) s1 += (x[k] - m) * (x[k - 1] - m);
    EXPECT_NEAR(std::sqrt(ss / static_cast<double>(n)), 0.1, 0.01);
    EXPECT_NEAR(s1 / ss, std::exp(-0.1 / 2), 0.01);
    // The same seed gives the same reference; digitised references have the
    // drawn number of sorted points inside the record.
    std::mt19937_64 g2(3);
    EXPECT_EQ(measure(t, {{"x", y}}, nm, g2).channels[0].second, x);
    NoiseModel dg;
    dg.points = 80;
    dg.cfc = 180;
    std::mt19937_64 g3(4);
    const Reference d = measure(t, {{"x", y}}, dg, g3);
    ASSERT_EQ(d.t.size(), 80u);
    EXPECT_TRUE(std::is_sorted(d.t.begin(), d.t.end()));
    EXPECT_DOUBLE_EQ(d.t.front(), 0.0);
    EXPECT_DOUBLE_EQ(d.t.back(), t.back());
}

// A filtered constant plus a drift and an offset: CFC keeps DC, so the
// mean offset and the end drift come through (the sign is drawn).
TEST(IndependentTruth, OffsetAndDriftSurviveTheFilter) {
    const size_t n = 2001;
    std::vector<double> t(n), y(n, 2.0);
    for (size_t k = 0; k < n; ++k) t[k] = 1e-4 * static_cast<double>(k);
    NoiseModel nm;
    nm.snr_db = 0;  // no noise
    nm.offset = 0.01;
    nm.drift = 0.02;
    nm.cfc = 60;
    std::mt19937_64 g(5);
    const Reference r = measure(t, {{"x", y}}, nm, g);
    const auto& x = r.channels[0].second;
    EXPECT_NEAR(std::abs(x.front() - 2.0), 0.02, 1e-3);       // offset 1 % of RMS 2 (filter start-up in steady state)
    EXPECT_NEAR(std::abs(x.back() - x.front()), 0.04, 2e-3);  // drift 2 % of 2 over the record
}

// The CI subset: two bench draws from one seed, one in-catalog and one
// effect-free, parameter-only or out-of-catalog, with the lab noise model.
// Seed 94718 is the draw that a clock seed found failing (2026-12-21): a
// pure rescaling (stiffness x 1.48, damping x 0.91, 34.6 dB AR(1), offset
// and drift 0.8-0.9 % of RMS) named stiffness_decay at confidence 0.93,
// the effect adding 0.8 % of RMS; the min_change floor made it recalibrate.
// Its in-catalog draw is a time offset. Asserted per draw, the two rare-event targets: no draw
// gets a wrong effect named with confidence >= 0.95 (target <= 2 % of
// draws), an effect-free or parameter-only draw gets no effect named
// (<= 5 %). Whether an in-catalog draw is named top-1 (target 90 %) and an
// out-of-catalog one left unnamed (80 %) is printed, not asserted: two
// draws cannot measure those rates, and bench/truth_bench measured them
// below target (bench/README.md).
TEST(TruthDraws, FixedSeedSubset) {
    const char* env = std::getenv("NECKVAL_TRUTH_SEED");
    const unsigned long seed = env ? std::strtoul(env, nullptr, 10) : 94718ul;
    std::printf(
        "truth seed %lu; rerun: NECKVAL_TRUTH_SEED=%lu build/tests/diagnosis/test_truth_draws "
        "--gtest_filter=TruthDraws.*\n",
        seed, seed);
    const auto& in = listMechanisms("in_catalog");
    std::vector<std::string> other = listMechanisms("none");
    for (const char* k : {"parameter_only", "out_of_catalog"})
        for (const auto& id : listMechanisms(k)) other.push_back(id);
    const std::vector<std::string> picks = {in[seed % in.size()], other[(seed / in.size()) % other.size()]};
    for (size_t i = 0; i < picks.size(); ++i) {
        TrialRequest rq;
        rq.index = static_cast<int>(i);
        rq.seed = seed;
        rq.mechanism = picks[i];
        rq.noise = "lab";
        const TrialOutcome o = runTrial(biosid(), rq);
        SCOPED_TRACE("seed " + std::to_string(seed) + ": " + o.truth.dump());
        std::printf("  %s -> %s (confidence %.3f) %s\n", picks[i].c_str(), o.verdict.c_str(), o.confidence,
                    o.right ? "right" : "WRONG");
        EXPECT_FALSE(o.wrong_confident) << "a wrong effect named with confidence " << o.confidence;
        if (o.kind == "none" || o.kind == "parameter_only") {
            EXPECT_FALSE(o.named) << o.verdict;
        }
    }
}

// One fixed-seed draw of a VDT truth (the two tests below): mechanism
// seed % N of the case's mechanism list (kinds in turn), the lab noise
// model, diagnosed blind; the same two rare-event assertions as above;
// whether the verdict is right is printed (bench/README.md has the rates).
void checkVdtFixedSeedDraw(const std::string& benchCase, const std::string& caseDir,
                           const std::vector<std::string>& (*list)(const std::string&),
                           TrialOutcome (*run)(const CaseSpec&, const TrialRequest&)) {
    const char* env = std::getenv("NECKVAL_TRUTH_SEED");
    const unsigned long seed = env ? std::strtoul(env, nullptr, 10) : 94718ul;
    std::vector<std::string> all;
    for (const char* k : {"in_catalog", "none", "parameter_only", "out_of_catalog"})
        for (const auto& id : list(k)) all.push_back(id);
    const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/" + caseDir);
    TrialRequest rq;
    rq.index = 0;
    rq.seed = seed;
    rq.mechanism = all[seed % all.size()];
    rq.noise = "lab";
    std::printf("%s truth seed %lu; rerun: build/bench/neckval_truth_bench --case %s --seed %lu --draws 1 --mechanisms %s\n",
                caseDir.c_str(), seed, benchCase.c_str(), seed, rq.mechanism.c_str());
    const TrialOutcome o = run(cs, rq);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + o.truth.dump());
    std::printf("  %s (RMS change %.1f %%) -> %s (confidence %.3f) %s\n", rq.mechanism.c_str(), 100 * o.rms_change,
                o.verdict.c_str(), o.confidence, o.right ? "right" : "WRONG");
    EXPECT_FALSE(o.wrong_confident) << "a wrong effect named with confidence " << o.confidence;
    if (o.kind == "none" || o.kind == "parameter_only") {
        EXPECT_FALSE(o.named) << o.verdict;
    }
}

// VDT L7 (tests/common/truth/vdt_truth.h: the hand-derived torso-neck-head
// equations by their own RK4; about 10 s): seed 94718 draws mechanism 8 of
// 11, dry friction on the slip, out of the catalog.
TEST(TruthDraws, VdtL7FixedSeedDraw) { checkVdtFixedSeedDraw("vdt-l7", "vdt-10gz-l7", listVdtMechanisms, runVdtTrial); }

// VDT B9 (tests/common/truth/vdt_b9_truth.h: Lagrange's equations of the
// torso-neck-head system by their own 3/8-rule RK4; 12 s of CPU, 19-40 s
// wall on a loaded machine), diagnosed on table_4_2 with head_accel_z, head_accel_x and
// head_rotation compared: seed 94718 draws mechanism 2 of 12,
// velocity-squared damping on the slip, in the catalog.
TEST(TruthDraws, VdtB9FixedSeedDraw) { checkVdtFixedSeedDraw("vdt-b9", "vdt-10gz-b9", listB9Mechanisms, runVdtB9Trial); }

}  // namespace
}  // namespace neckval::truth
