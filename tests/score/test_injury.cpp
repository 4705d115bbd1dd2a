// Tests of HIC (brute force, closed-form half-sine), Nij and neck peaks.
#include <gtest/gtest.h>

#include <cmath>

#include "score/injury.h"
#include "test_curves.h"

namespace neckval {
namespace {

using test::grid;
using test::halfSine;
using test::kPi;


// Integral of the linear interpolant over [t1, t2], summed piece by piece
// (midpoint of each piece is exact for a linear function).
double integrateDirect(const std::vector<double>& t, const std::vector<double>& a, double t1,
                       double t2) {
    double sum = 0;
    for (std::size_t k = 0; k + 1 < t.size(); ++k) {
        const double lo = std::max(t1, t[k]), hi = std::min(t2, t[k + 1]);
        if (hi <= lo) continue;
        const double mid = 0.5 * (lo + hi);
        const double value = a[k] + (a[k + 1] - a[k]) * (mid - t[k]) / (t[k + 1] - t[k]);
        sum += value * (hi - lo);
    }
    return sum;
}

double hicFormula(double integral, double width) {
    return integral > 0 ? width * std::pow(integral / width, 2.5) : 0.0;
}

// Brute force: every sample pair up to the width, plus width-W windows slid
// in steps of dt/50, each integral computed from scratch.
double bruteForceHic(const std::vector<double>& t, const std::vector<double>& a, double W) {
    double best = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
        for (std::size_t j = i + 1; j < t.size() && t[j] - t[i] <= W + 1e-12; ++j)
            best = std::max(best, hicFormula(integrateDirect(t, a, t[i], t[j]), t[j] - t[i]));
    const double step = (t[1] - t[0]) / 50;
    for (double t1 = t.front(); t1 + W <= t.back(); t1 += step)
        best = std::max(best, hicFormula(integrateDirect(t, a, t1, t1 + W), W));
    return best;
}

TEST(Hic, MatchesBruteForceOnIrregularPulse) {
    const std::vector<double> t = grid(260, 2e-4);
    std::vector<double> a(t.size());
    for (std::size_t i = 0; i < t.size(); ++i)  // two bumps and some negative dips
        a[i] = 60 * std::exp(-std::pow((t[i] - 0.015) / 0.004, 2)) +
               90 * std::exp(-std::pow((t[i] - 0.032) / 0.003, 2)) + 8 * std::sin(700 * t[i]);
    for (double W : {0.015, 0.036, 0.004}) {
        const HicResult r = calcHic(t, a, W);
        const double brute = bruteForceHic(t, a, W);
        // 1e-6 relative: the brute force slides in steps of dt/50, so it can only
        // fall short of the exact optimum by a second-order amount.
        EXPECT_NEAR(r.hic, brute, 1e-6 * brute) << "W " << W;
        EXPECT_GE(r.hic, brute * (1 - 1e-12));
        EXPECT_LE(r.t2 - r.t1, W + 1e-12);
        EXPECT_NEAR(r.hic, hicFormula(integrateDirect(t, a, r.t1, r.t2), r.t2 - r.t1), 1e-9 * r.hic);
        EXPECT_EQ(r.window_max, W);
    }
}

// Half-sine A sin(pi t / T): the best window is centred, of width D with
// HIC(D) = D^-1.5 (2 A T / pi sin(pi D / 2T))^2.5; unconstrained optimum at
// x = pi D / 2T solving tan x = 5x/3, else D = max window.
double halfSineHic(double A, double T, double W, double* width) {
    double lo = 0.5, hi = 1.5;  // tan x - 5x/3 changes sign once in here
    for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (std::tan(mid) - 5 * mid / 3 < 0 ? lo : hi) = mid;
    }
    const double D = std::min(W, 2 * T * lo / kPi);
    *width = D;
    return std::pow(D, -1.5) * std::pow(2 * A * T / kPi * std::sin(kPi * D / (2 * T)), 2.5);
}

TEST(Hic, HalfSineClosedFormUnconstrained) {
    const double A = 80, T = 0.010, t0 = 0.005;
    const std::vector<double> t = grid(2001, 1e-5);
    const std::vector<double> a = halfSine(t, t0, T, A);
    double D = 0;
    const double expected = halfSineHic(A, T, 0.015, &D);
    EXPECT_LT(D, 0.015);  // this case really is unconstrained (D ~ 0.67 T)
    const HicResult r = calcHic(t, a, 0.015);
    // 1e-5 relative: linear interpolation of the sine (O(dt^2/T^2)) and window
    // ends snapped to the 10 us grid.
    EXPECT_NEAR(r.hic, expected, 1e-5 * expected);
    EXPECT_NEAR(r.t1, t0 + T / 2 - D / 2, 2e-5);  // 2e-5 s: two samples; flat optimum
    EXPECT_NEAR(r.t2, t0 + T / 2 + D / 2, 2e-5);
    const HicResult r36 = calcHic(t, a, 0.036);
    EXPECT_NEAR(r36.hic, r.hic, 1e-9 * r.hic);  // optimum narrower than both limits
}

TEST(Hic, HalfSineClosedFormWidthLimited) {
    const double A = 50, T = 0.030, t0 = 0.0020037;  // off-grid: optimal ends fall between samples
    const std::vector<double> t = grid(3601, 1e-5);
    const std::vector<double> a = halfSine(t, t0, T, A);
    double D = 0;
    const double expected15 = halfSineHic(A, T, 0.015, &D);
    EXPECT_DOUBLE_EQ(D, 0.015);
    const HicResult r15 = calcHic(t, a, 0.015);
    EXPECT_NEAR(r15.hic, expected15, 1e-6 * expected15);  // 1e-6: interpolating the sine only
    EXPECT_NEAR(r15.t2 - r15.t1, 0.015, 1e-12);
    EXPECT_NEAR(0.5 * (r15.t1 + r15.t2), t0 + T / 2, 1e-7);  // centred on the peak
    const double expected36 = halfSineHic(A, T, 0.036, &D);
    EXPECT_LT(D, 0.036);
    EXPECT_NEAR(calcHic(t, a, 0.036).hic, expected36, 1e-5 * expected36);  // as unconstrained case
}

TEST(Hic, EdgeCases) {
    EXPECT_EQ(calcHic({0, 0.001, 0.002}, {-1, -2, -1}, 0.015).hic, 0.0);  // no positive integral
    // Record shorter than the window: the whole record, by hand: 0.002 * 10^2.5.
    EXPECT_NEAR(calcHic({0, 0.001, 0.002}, {10, 10, 10}, 0.015).hic, 0.002 * std::pow(10, 2.5), 1e-12);
    EXPECT_THROW(calcHic({0, 0.001}, {1, 2}, 0), std::invalid_argument);
    EXPECT_THROW(calcHic({0, 0.001, 0.001}, {1, 2, 3}, 0.015), std::invalid_argument);
}

TEST(Nij, HandCases) {
    const std::vector<double> t{0.0, 0.1};
    // Pure tension at the intercept: Nij = 1; Moc = 0 counts as flexion.
    NijResult r = calcNij(t, {0, 0}, {0, 6806}, {0, 0});
    EXPECT_DOUBLE_EQ(r.nij_max, 1.0);
    EXPECT_EQ(r.mode, "NTF");
    EXPECT_DOUBLE_EQ(r.time, 0.1);
    // Half compression + half extension: 0.5 + 0.5.
    r = calcNij(t, {0, 0}, {0, -3080}, {0, -67.5});
    EXPECT_DOUBLE_EQ(r.nij_max, 1.0);
    EXPECT_EQ(r.mode, "NCE");
    EXPECT_DOUBLE_EQ(r.nce, 1.0);
    EXPECT_EQ(r.ntf, 0.0);  // Fz=0, My=0 at t=0 is NTF with Nij 0
    // Shear moves the moment to the condyle: Moc = My - 0.01778 Fx.
    r = calcNij(t, {0, -1000}, {0, 0}, {0, 0});
    EXPECT_NEAR(r.moc_Nm[1], 17.78, 1e-12);  // 1e-12: rounding
    EXPECT_NEAR(r.nij_max, 17.78 / 310, 1e-12);
    EXPECT_EQ(r.mode, "NTF");
    // Tension with extension, Fx turning flexion My into extension at the condyle.
    r = calcNij(t, {0, 10000}, {0, 3403}, {0, 110.3});  // Moc = 110.3 - 177.8 = -67.5
    EXPECT_NEAR(r.nij_max, 0.5 + 0.5, 1e-12);
    EXPECT_EQ(r.mode, "NTE");
    // Compression with flexion, custom intercepts.
    NijIntercepts custom;
    custom.compression_N = 1000;
    custom.flexion_Nm = 100;
    custom.condyle_offset_m = 0;
    r = calcNij(t, {0, 0}, {0, -250}, {0, 50}, custom);
    EXPECT_NEAR(r.nij_max, 0.75, 1e-12);
    EXPECT_EQ(r.mode, "NCF");
}

TEST(NeckPeaks, HandCase) {
    const std::vector<double> t{0, 1, 2, 3};
    const NeckPeaks p = calcNeckPeaks(t, {0, -200, 100, 0}, {500, -800, 1200, 0}, {10, -20, 5, 30}, 0.01778);
    EXPECT_EQ(p.tension.value, 1200);
    EXPECT_EQ(p.tension.time, 2);
    EXPECT_EQ(p.compression.value, 800);
    EXPECT_EQ(p.compression.time, 1);
    EXPECT_EQ(p.shear.value, 200);
    EXPECT_NEAR(p.flexion.value, 30, 1e-12);
    EXPECT_EQ(p.flexion.time, 3);
    EXPECT_NEAR(p.extension.value, 20 - 0.01778 * 200, 1e-12);  // Moc = -20 - 0.01778 * (-200)
    EXPECT_EQ(p.extension.time, 1);
}

// The channels injury_outputs gives (Fx, Fy, Fz, Mx, My, any of them
// absent) on a hand-made 6-sample series whose peaks are known by
// construction. Values and times are samples, so they are compared exactly
// where no arithmetic touches them; the shear 3-4-5 resultant and the
// condyle moment My - d Fx go through one multiply-add each and are held to
// 1e-12 N / N m (a few ulps of values below 1e4).
TEST(NeckPeaks, LateralShearLateralMomentAndEndOfRun) {
    const std::vector<double> t{0, 0.001, 0.002, 0.003, 0.004, 0.005};  // s
    NeckLoadSeries L;
    L.Fx_N = {0, 30, -60, 10, 0, 0};
    L.Fy_N = {0, -40, 80, 0, 0, 90};        // |(Fx, Fy)|: 0, 50, 100, 10, 0, 90
    L.Fz_N = {0, 100, -50, 300, 200, 400};  // the largest tension on the last sample
    L.Mx_Nm = {0, 5, -12, 3, 8, -4};
    L.My_Nm = {0, 10, -20, 4, 2, 1};
    L.condyle_offset_m = 0.02;
    const NeckPeaks p = calcNeckPeaks(t, L);
    EXPECT_TRUE(p.tension.present);
    EXPECT_EQ(p.tension.value, 400);
    EXPECT_EQ(p.tension.time, 0.005);
    EXPECT_TRUE(p.tension.at_end);  // still rising when the run ends: no peak
    EXPECT_EQ(p.compression.value, 50);
    EXPECT_EQ(p.compression.time, 0.002);
    EXPECT_FALSE(p.compression.at_end);
    EXPECT_NEAR(p.shear.value, 100, 1e-12);  // Fx -60, Fy 80: the lateral shear counts
    EXPECT_EQ(p.shear.time, 0.002);
    EXPECT_FALSE(p.shear.at_end);
    EXPECT_EQ(p.lateral_bent_left.value, 8);
    EXPECT_EQ(p.lateral_bent_left.time, 0.004);
    EXPECT_EQ(p.lateral_bent_right.value, 12);
    EXPECT_EQ(p.lateral_bent_right.time, 0.002);
    EXPECT_FALSE(p.lateral_bent_right.at_end);
    // Moc = My - 0.02 Fx: 0, 9.4, -18.8, 3.8, 2, 1.
    EXPECT_NEAR(p.flexion.value, 10 - 0.02 * 30, 1e-12);
    EXPECT_EQ(p.flexion.time, 0.001);
    EXPECT_NEAR(p.extension.value, 20 - 0.02 * 60, 1e-12);
    EXPECT_EQ(p.extension.time, 0.002);

    // Fy alone (no Fx): the shear is |Fy| and Moc is My as measured; the
    // lateral moment absent: no lateral peaks.
    NeckLoadSeries side;
    side.Fy_N = L.Fy_N;
    side.My_Nm = L.My_Nm;
    const NeckPeaks q = calcNeckPeaks(t, side);
    EXPECT_FALSE(q.tension.present);
    EXPECT_FALSE(q.lateral_bent_left.present);
    EXPECT_EQ(q.shear.value, 90);
    EXPECT_EQ(q.shear.time, 0.005);
    EXPECT_TRUE(q.shear.at_end);
    EXPECT_EQ(q.flexion.value, 10);
    EXPECT_EQ(q.extension.value, 20);

    // A sense that never occurs: 0 at t[0], not at the end.
    NeckLoadSeries tensile;
    tensile.Fz_N = {0, 1, 2, 1, 0, 0};
    const NeckPeaks r = calcNeckPeaks(t, tensile);
    EXPECT_EQ(r.compression.value, 0);
    EXPECT_EQ(r.compression.time, 0);
    EXPECT_FALSE(r.compression.at_end);
    EXPECT_EQ(r.tension.value, 2);
    EXPECT_EQ(r.tension.time, 0.002);

    // A series of another length is refused.
    tensile.Mx_Nm = {1, 2};
    EXPECT_THROW(calcNeckPeaks(t, tensile), std::invalid_argument);
}

}  // namespace
}  // namespace neckval
