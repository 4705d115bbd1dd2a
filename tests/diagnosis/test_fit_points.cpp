// A sparse, irregularly digitised reference is compared at its own points
// (makeFitTarget, issue 15), checked on a closed form: a half-sine pulse
// y(t) = A sin(pi t / L) read at irregular points with none at its peak.
// On its own points, a model whose dense series is the truth leaves only
// the model's own linear-interpolation error, at most h^2 / 8 max|y''| =
// h^2 A pi^2 / (8 L^2) per sample (h the model's output step); on the old
// grid, the reference's chord between the two points t = L/2 -+ delta
// reads A cos(pi delta / L) at the peak, a misfit of A (1 - cos(pi delta /
// L)) there that the fit would take for the model's.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "diagnose/diagnose.h"
#include "diagnose/fit.h"
#include "signal/resample.h"

namespace neckval {
namespace {

constexpr double kA = 10.0;     // N m: a peak moment of BioSID's size
constexpr double kL = 0.100;    // s: the pulse's duration
constexpr double kDt = 0.5e-3;  // s: the case's output step (the fit grid's)

double truth(double t) { return kA * std::sin(M_PI * t / kL); }

CaseSpec pulseCase() {
    CaseSpec cs;
    cs.path = "pulse/case.toml";
    cs.sim.t_end = kL;
    cs.sim.output_dt = kDt;
    cs.scoring.t_start = 0;
    cs.scoring.t_end = kL;
    ChannelSpec ch;
    ch.name = "hn_moment";
    ch.unit = "N m";
    cs.channels.push_back(ch);
    return cs;
}

// Irregular points, 1.9-12 ms apart, symmetric about the peak at 50 ms with
// none between 44 and 56 ms (delta = 6 ms).
const std::vector<double> kPoints = {0, 0.0031, 0.0097, 0.0172, 0.0220, 0.0305, 0.0379, 0.0440,
                                     0.0560, 0.0613, 0.0702, 0.0788, 0.0851, 0.0936, 0.0955, 0.100};
constexpr double kDelta = 0.006;

std::vector<double> sampled(const std::vector<double>& t) {
    std::vector<double> y;
    for (double v : t) y.push_back(truth(v));
    return y;
}

// The model's dense output: the truth on the output grid.
std::vector<double> denseTime() {
    std::vector<double> t;
    for (int k = 0; k * kDt <= kL + 1e-12; ++k) t.push_back(k * kDt);
    return t;
}

TEST(FitPoints, SparseReferenceIsComparedAtItsOwnPoints) {
    const CaseSpec cs = pulseCase();
    const FitTarget T = makeFitTarget(cs, kPoints, {{"hn_moment", sampled(kPoints)}});
    ASSERT_TRUE(T.own_points);
    EXPECT_NEAR(T.ref_max_step, 0.012, 1e-12);  // the gap across the peak
    ASSERT_EQ(T.t, kPoints);                    // the points themselves, not a grid
    ASSERT_EQ(T.ref.size(), 1u);
    for (size_t k = 0; k < kPoints.size(); ++k) EXPECT_EQ(T.ref[0][k], truth(kPoints[k])) << k;  // copied, not interpolated
    // The scale is still the reference's RMS over its samples.
    double ss = 0;
    for (double v : T.ref[0]) ss += v * v;
    EXPECT_NEAR(T.scale[0], std::sqrt(ss / static_cast<double>(kPoints.size())), 1e-12 * kA);

    // A model equal to the truth: only its own interpolation error is left.
    const std::vector<double> st = denseTime();
    const Evaluation e = scoreOnTarget(T, st, {sampled(st)});
    ASSERT_TRUE(e.ok);
    const double emax = kDt * kDt / 8 * kA * M_PI * M_PI / (kL * kL);  // 3.1e-4 N m
    for (size_t k = 0; k < kPoints.size(); ++k) EXPECT_LE(std::abs(e.sim[0][k] - T.ref[0][k]), emax * (1 + 1e-9)) << k;
    EXPECT_LE(e.objective, std::pow(emax / T.scale[0], 2));  // ~2e-9: 0 to the model's interpolation floor
}

TEST(FitPoints, TheOldChordGridCutsThePeak) {
    // What makeFitTarget did before for every reference: the points
    // interpolated linearly onto the grid k * output_dt.
    const CaseSpec cs = pulseCase();
    FitTarget G;
    G.output_dt = kDt;
    G.t = denseTime();
    G.channels = {"hn_moment"};
    G.ref = {interpLinear(kPoints, sampled(kPoints), G.t)};
    double ss = 0;
    for (double v : G.ref[0]) ss += v * v;
    G.scale = {std::sqrt(ss / static_cast<double>(G.t.size()))};
    G.weight = {1.0};
    const size_t kPeak = 100;  // t = 50 ms
    ASSERT_NEAR(G.t[kPeak], kL / 2, 1e-12);
    // The chord between L/2 -+ delta reads A cos(pi delta / L) at the peak.
    EXPECT_NEAR(G.ref[0][kPeak], kA * std::cos(M_PI * kDelta / kL), 1e-12 * kA);
    const std::vector<double> st = denseTime();
    const Evaluation e = scoreOnTarget(G, st, {sampled(st)});
    ASSERT_TRUE(e.ok);
    const double peakMisfit = kA * (1 - std::cos(M_PI * kDelta / kL));  // 0.177 N m, 1.8 % of the peak
    EXPECT_NEAR(e.sim[0][kPeak] - G.ref[0][kPeak], peakMisfit, 1e-9 * kA);
    // The peak sample alone puts the old objective above this, > 1e2 times
    // the own points' floor: the chords are read as the model's misfit.
    const double jPeak = std::pow(peakMisfit / G.scale[0], 2) / static_cast<double>(G.t.size());
    EXPECT_GE(e.objective, jPeak);
    const FitTarget T = makeFitTarget(cs, kPoints, {{"hn_moment", sampled(kPoints)}});
    EXPECT_GT(e.objective, 100 * scoreOnTarget(T, st, {sampled(st)}).objective);
}

TEST(FitPoints, DenseReferencesKeepTheGrid) {
    const CaseSpec cs = pulseCase();
    // 0.1 ms (BioSID, Kang) and exactly the grid step (NBDL's 0.5 ms): the
    // grid, the reference interpolated onto it.
    for (double h : {0.1e-3, kDt}) {
        std::vector<double> t;
        for (int k = 0; k * h <= kL + 1e-12; ++k) t.push_back(k * h);
        const FitTarget T = makeFitTarget(cs, t, {{"hn_moment", sampled(t)}});
        EXPECT_FALSE(T.own_points) << h;
        ASSERT_EQ(T.t.size(), 201u) << h;  // 0-100 ms every 0.5 ms
        for (size_t k = 0; k < T.t.size(); ++k) EXPECT_EQ(T.t[k], static_cast<double>(k) * kDt);
    }
}

TEST(FitPoints, TooFewSparsePointsAreRejected) {
    const CaseSpec cs = pulseCase();
    const std::vector<double> t = {0, 0.030, 0.055, 0.080};  // the interval ends at the reference's last point
    try {
        makeFitTarget(cs, t, {{"hn_moment", sampled(t)}}, 400, "digitised.csv");
        FAIL() << "4 sparse points accepted";
    } catch (const std::invalid_argument& ex) {
        const std::string m = ex.what();
        EXPECT_NE(m.find("digitised.csv: reference time: 4 point(s) inside the fit interval [0, 80] ms"), std::string::npos) << m;
        EXPECT_NE(m.find("largest step 30 ms against the 0.5 ms fit grid"), std::string::npos) << m;
        EXPECT_NE(m.find("expected at least 5"), std::string::npos) << m;
    }
}

// The residual diagnostics on irregular points: the structured part's
// window is in time, and a pure offset and drift (which it removes) leave
// 0; a 10 Hz misfit of amplitude a, slower than the 20 ms window,
// keeps most of its RMS a / sqrt(2) (a moving average of width w keeps
// sinc(f w) = 0.94 of a 10 Hz sine at 20 ms).
TEST(FitPoints, StructuredPartOnIrregularPoints) {
    std::vector<double> drift, slow;
    for (double t : kPoints) {
        drift.push_back(0.3 + 2.0 * t);
        slow.push_back(0.1 * std::cos(2 * M_PI * 10 * t));  // one period over 0-100 ms: no offset or slope to remove
    }
    EXPECT_LT(calcStructuredPart(kPoints, drift, 1.0), 1e-12);
    const double s = calcStructuredPart(kPoints, slow, 1.0);
    EXPECT_GT(s, 0.5 * 0.1 / std::sqrt(2.0));  // the slow misfit stays (irregular points: a loose bound)
    EXPECT_LT(s, 1.2 * 0.1 / std::sqrt(2.0));
}

// Ljung-Box on a few points: lags at most a quarter of them, a finite Q.
TEST(FitPoints, LjungBoxOnFewPointsIsFinite) {
    const CaseSpec cs = pulseCase();
    const std::vector<double> t = {0, 0.013, 0.029, 0.041, 0.058, 0.066, 0.081, 0.100};
    const FitTarget T = makeFitTarget(cs, t, {{"hn_moment", sampled(t)}});
    ASSERT_TRUE(T.own_points);
    std::vector<double> r, input(t.size(), 0.0);
    for (size_t k = 0; k < t.size(); ++k) r.push_back(k % 2 ? 0.01 : -0.01);
    const ResidualStats rs = testResidual(T, 0, input, r, "nominal");
    EXPECT_TRUE(std::isfinite(rs.ljung_box_q));
    // 8 points: lag 2, the chi-square 95 % quantile for 2 dof, 5.991 in the
    // tables (Wilson-Hilferty, as the code computes it, within 0.1).
    EXPECT_NEAR(rs.ljung_box_crit, 5.991, 0.1);
    EXPECT_FALSE(rs.white);  // alternating signs: lag-1 correlation -1
}

}  // namespace
}  // namespace neckval
