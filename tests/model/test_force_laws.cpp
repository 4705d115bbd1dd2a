// Joint torque laws (model/force_laws.h) against closed forms. Every
// tolerance states why it is what it is. Angles in the comments are degrees
// for readability; the code works in SI (rad).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include "model/force_laws.h"

using namespace neckval;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInLb = 0.0254 * 4.4482216152605;  // N m, exact definitions

// Seed 001 Table I, Part 572 column, HN joint, in SI.
AtbFlexureParams atb572HN() {
    AtbFlexureParams p;
    p.k1 = 35.0 * kInLb / kDeg;  // 35 in-lb/deg
    p.c = 0.15 * kInLb / kDeg;   // 0.15 in-lb-sec/deg
    p.f = 50.0 * kInLb;          // 50 in-lb
    p.om_full = 30.0 * kDeg;     // 30 deg/s
    p.th_stop = 90.0 * kDeg;
    p.k_stop = 10.0 * p.k1;  // not in Table I: a stiff stop
    p.E = 0.63;
    return p;
}

// A 1-DOF rotor I th'' = M - tau(th, th'), integrated with classic RK4.
// `tau` may keep history (its second argument says whether this call ends
// a step, so that a hysteresis anchor is updated only there).
struct Rotor {
    double I;
    std::function<double(double th, double om)> tau;
    double M = 0;
    void step(double& th, double& om, double h) const {
        auto f = [&](double t, double w, double& dt, double& dw) {
            dt = w;
            dw = (M - tau(t, w)) / I;
        };
        double k1t, k1w, k2t, k2w, k3t, k3w, k4t, k4w;
        f(th, om, k1t, k1w);
        f(th + 0.5 * h * k1t, om + 0.5 * h * k1w, k2t, k2w);
        f(th + 0.5 * h * k2t, om + 0.5 * h * k2w, k3t, k3w);
        f(th + h * k3t, om + h * k3w, k4t, k4w);
        th += h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
        om += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
    }
};

// Settles the rotor under a constant moment from rest at 0: returns the angle.
double settle(const Rotor& r, double h, double t_end) {
    double th = 0, om = 0;
    for (double t = 0; t < t_end; t += h) r.step(th, om, h);
    return th;
}

// Head-like rotor: Hybrid III head about the occipital condyles (seed 003 eq.
// 11: J_C + m_C l11^2), kg m^2.
constexpr double kHeadI = 0.0159 + 4.498 * 0.051 * 0.051;

}  // namespace

// ---------------------------------------------------------------- ATB flexure

TEST(AtbFlexure, StaticDeflectionQuadraticSpring) {
    AtbFlexureParams p;
    p.k1 = 35.0 * kInLb / kDeg;  // 226.6 N m/rad
    p.k2 = 150.0;                // N m/rad^2 (not in Table I; makes the quadratic term matter)
    const double M = 40.0;       // N m
    // k1 th + k2 th^2 = M (th > 0): th = 2M / (k1 + sqrt(k1^2 + 4 k2 M)),
    // the cancellation-free root of the quadratic.
    const double th = 2 * M / (p.k1 + std::sqrt(p.k1 * p.k1 + 4 * p.k2 * M));
    // Residual at the closed-form root: round-off of a few products.
    EXPECT_NEAR(calcAtbFlexureTorque(p, th, 0), M, 1e-12 * M);
    // th|th| makes the spring odd: the same deflection the other way.
    EXPECT_NEAR(calcAtbFlexureTorque(p, -th, 0), -M, 1e-12 * M);
    // Dynamic: the damped rotor under M settles at the root. Critical
    // damping about the root; 0.5 s is > 40 time constants, so the remaining
    // transient is < 1e-12 rad; RK4 with h = 1e-5 s is exact at rest.
    AtbFlexureParams d = p;
    d.c = 2 * std::sqrt((p.k1 + 2 * p.k2 * th) * kHeadI);
    Rotor r{kHeadI, [&](double t, double w) { return calcAtbFlexureTorque(d, t, w); }, M};
    EXPECT_NEAR(settle(r, 1e-5, 0.5), th, 1e-10);
    r.M = -M;
    EXPECT_NEAR(settle(r, 1e-5, 0.5), -th, 1e-10);
}

TEST(AtbFlexure, StaticDeflectionCubicSpring) {
    AtbFlexureParams p;
    p.k1 = 35.0 * kInLb / kDeg;
    p.k3 = 400.0;  // N m/rad^3 (stiffening)
    const double M = 120.0;
    // th^3 + a th - b = 0, a = k1/k3 > 0, b = M/k3: one real root (Cardano).
    const double a = p.k1 / p.k3, b = M / p.k3;
    const double s = std::sqrt(b * b / 4 + a * a * a / 27);
    const double th = std::cbrt(b / 2 + s) + std::cbrt(b / 2 - s);
    // Cardano loses a few digits to cancellation between the two cube roots.
    EXPECT_NEAR(calcAtbFlexureTorque(p, th, 0), M, 1e-9 * M);
    EXPECT_NEAR(calcAtbFlexureTorque(p, -th, 0), -M, 1e-9 * M);
    AtbFlexureParams d = p;
    d.c = 2 * std::sqrt((p.k1 + 3 * p.k3 * th * th) * kHeadI);
    const Rotor r{kHeadI, [&](double t, double w) { return calcAtbFlexureTorque(d, t, w); }, M};
    // 1e-9 rad: the Cardano root's own round-off dominates.
    EXPECT_NEAR(settle(r, 1e-5, 0.5), th, 1e-9);
}

TEST(AtbFlexure, StaticDeflectionAgainstTheStop) {
    AtbFlexureParams p;
    p.k1 = 35.0 * kInLb / kDeg;
    p.th_stop = 30.0 * kDeg;  // Table I, L column HN stop
    p.k_stop = 2000.0;
    p.E = 0.63;
    // Below the stop: th = M/k1. Beyond: k1 th + k_stop (th - th_stop) = M.
    const double M1 = 0.5 * p.k1 * p.th_stop;
    EXPECT_NEAR(calcAtbFlexureTorque(p, M1 / p.k1, 0), M1, 1e-12 * M1);
    const double M2 = 3.0 * p.k1 * p.th_stop;
    const double th2 = (M2 + p.k_stop * p.th_stop) / (p.k1 + p.k_stop);
    ASSERT_GT(th2, p.th_stop);
    EXPECT_NEAR(calcAtbFlexureTorque(p, th2, 0), M2, 1e-12 * M2);
    // At rest (om = 0) the stop is "loading": the full stiffness holds it.
    // Dynamic settle with E > 0 (unloading softened) still ends at th2:
    // damping c critical for the stop stiffness; 1e-9 rad as above.
    AtbFlexureParams d = p;
    d.c = 2 * std::sqrt((p.k1 + p.k_stop) * kHeadI);
    const Rotor r{kHeadI, [&](double t, double w) { return calcAtbFlexureTorque(d, t, w); }, M2};
    EXPECT_NEAR(settle(r, 1e-5, 0.5), th2, 1e-9);
}

TEST(AtbFlexure, ViscousTermIsLinearInRate) {
    const AtbFlexureParams base = atb572HN();
    AtbFlexureParams p = base;
    p.f = 0;                                 // isolate the viscous term
    for (double th : {-0.5, 0.0, 0.3, 1.2})  // 1.2 rad is in no stop (90 deg)
        for (double om : {-20.0, -1.0, 0.5, 7.0}) {
            const double dv = calcAtbFlexureTorque(p, th, om) - calcAtbFlexureTorque(p, th, 0);
            // tau(th, om) - tau(th, 0) = c om exactly (round-off of one product).
            EXPECT_NEAR(dv, p.c * om, 1e-12 * (1 + std::abs(p.c * om))) << th << " " << om;
        }
}

TEST(AtbFlexure, CoulombRampSaturatesAtFullFrictionRate) {
    AtbFlexureParams p;
    p.f = 50.0 * kInLb;
    p.om_full = 30.0 * kDeg;
    // Linear ramp f om/om_full inside |om| <= om_full, f sgn(om) outside;
    // exact (one division and one product).
    const double tol = 1e-14 * p.f;
    EXPECT_NEAR(calcAtbFlexureTorque(p, 0.1, 0), 0, tol);
    EXPECT_NEAR(calcAtbFlexureTorque(p, 0.1, 0.25 * p.om_full), 0.25 * p.f, tol);
    EXPECT_NEAR(calcAtbFlexureTorque(p, 0.1, -0.5 * p.om_full), -0.5 * p.f, tol);
    EXPECT_NEAR(calcAtbFlexureTorque(p, 0.1, p.om_full), p.f, tol);
    EXPECT_NEAR(calcAtbFlexureTorque(p, 0.1, 1.0001 * p.om_full), p.f, tol);
    EXPECT_NEAR(calcAtbFlexureTorque(p, 0.1, 40 * p.om_full), p.f, tol);
    EXPECT_NEAR(calcAtbFlexureTorque(p, -0.1, -40 * p.om_full), -p.f, tol);
    // Continuous at om_full (no jump): the saturating branch meets the ramp.
    const double e = 1e-9 * p.om_full;
    EXPECT_NEAR(calcAtbFlexureTorque(p, 0, p.om_full - e), calcAtbFlexureTorque(p, 0, p.om_full + e),
                2e-9 * p.f);
}

TEST(AtbFlexure, StopEngagesBeyondStopAngleAndUnloadsWithOneMinusE) {
    AtbFlexureParams p;
    p.k1 = 35.0 * kInLb / kDeg;
    p.th_stop = 30.0 * kDeg;
    p.k_stop = 2000.0;
    p.E = 0.63;  // Table I, 572 HN
    const double tol = 1e-12 * 1000;
    const double d = 5.0 * kDeg, th = p.th_stop + d;
    // Just inside the stop: no stop torque, whatever the direction.
    const double in = p.th_stop - 1e-9;
    EXPECT_NEAR(calcAtbFlexureTorque(p, in, 1.0), p.k1 * in, tol);
    EXPECT_NEAR(calcAtbFlexureTorque(p, in, -1.0), p.k1 * in, tol);
    // Loading (th om > 0): full stop stiffness.
    EXPECT_NEAR(calcAtbFlexureTorque(p, th, 1.0), p.k1 * th + p.k_stop * d, tol);
    // Unloading (th om < 0): stop torque scaled by (1 - E).
    EXPECT_NEAR(calcAtbFlexureTorque(p, th, -1.0), p.k1 * th + (1 - p.E) * p.k_stop * d, tol);
    // Mirror side.
    EXPECT_NEAR(calcAtbFlexureTorque(p, -th, -1.0), -p.k1 * th - p.k_stop * d, tol);
    EXPECT_NEAR(calcAtbFlexureTorque(p, -th, 1.0), -p.k1 * th - (1 - p.E) * p.k_stop * d, tol);
    // Energy: loading 0 -> th_stop + d and back loses E of the stop energy,
    // E k_stop d^2 / 2 (the flexure spring returns all of its own). Midpoint
    // quadrature is exact on linear pieces; n = 7 x 30000 puts the stop
    // (30 of 35 deg) on a panel boundary, so only round-off remains.
    const int n = 210000;
    double work = 0;
    for (int dir : {+1, -1})
        for (int i = 0; i < n; ++i) {
            const double a = dir > 0 ? th * i / n : th * (n - i) / n;
            const double b = dir > 0 ? th * (i + 1) / n : th * (n - i - 1) / n;
            work += calcAtbFlexureTorque(p, 0.5 * (a + b), dir * 1.0) * (b - a);
        }
    EXPECT_NEAR(work, p.E * 0.5 * p.k_stop * d * d, 1e-9);
}

TEST(AtbFlexure, ElasticTorqueIsTheDerivativeOfElasticEnergy) {
    AtbFlexureParams p = atb572HN();
    p.k2 = 150;
    p.k3 = 400;
    p.th_stop = 0.6;
    for (double th : {-1.0, -0.3, 0.2, 0.59, 0.8}) {
        const double h = 1e-6;
        const double fd = (calcAtbFlexureElasticEnergy(p, th + h) - calcAtbFlexureElasticEnergy(p, th - h)) / (2 * h);
        // Central difference: error ~ h^2 E''' plus round-off E/h * 1e-16.
        EXPECT_NEAR(fd, calcAtbFlexureElasticTorque(p, th), 1e-6) << th;
        // And the elastic torque is the rate-free part of the full law minus friction.
        AtbFlexureParams q = p;
        q.c = 0;
        q.f = 0;
        EXPECT_NEAR(calcAtbFlexureTorque(q, th, 0.0), calcAtbFlexureElasticTorque(p, th), 1e-12);
    }
}

// ---------------------------------------------------------- nine-parameter law

namespace {
// Seed 003 simulation 2 (the model file's values).
NineParams sim2() {
    NineParams p;
    p.kl1 = 2.5 / kDeg;
    p.kl2 = 20.0 / kDeg;
    p.thl_break = 40 * kDeg;
    p.ku1 = p.kl1;
    p.ku2 = p.kl2;
    p.thu_break = 40 * kDeg;
    p.thu_zero = 0;
    p.kh = 20.0 / kDeg;
    p.c = 0.049 / kDeg;
    return p;
}
// The case's sim4 (assumed values): bilinear unloading not through the origin.
NineParams sim4() {
    NineParams p = sim2();
    p.ku1 = 1.8 / kDeg;
    p.ku2 = 14.0 / kDeg;
    p.thu_zero = 3.0 * kDeg;
    return p;
}
// sim3: linear loading, lower linear unloading through the origin, hysteresis.
NineParams sim3() {
    NineParams p = sim2();
    p.kl2 = p.kl1;
    p.ku1 = 1.8 / kDeg;
    p.ku2 = p.ku1;
    return p;
}
// sim1: linear 4.6 N m/deg, no dissipation (kh and the breaks as in the model).
NineParams sim1() {
    NineParams p = sim2();
    p.kl1 = p.kl2 = p.ku1 = p.ku2 = 4.6 / kDeg;
    p.c = 0;
    return p;
}
constexpr double kTolNm = 1e-10;  // N m: round-off on torques of up to ~1e3 N m
}  // namespace

TEST(NineParameter, LoadingPathBilinear) {
    const NineParams p = sim2();
    const HysteresisAnchor none{};
    // Hand values, N m: 2.5 x 30 = 75; 2.5 x 40 + 20 x 10 = 300 (seed 003 sim 2).
    EXPECT_NEAR(calcNineTorque({p.kl1, p.kl2, p.thl_break, p.ku1, p.ku2, p.thu_break, 0, p.kh, 0},
                               30 * kDeg, 1.0, none),
                75.0, kTolNm);
    EXPECT_NEAR(calcNineLoading(p, 50 * kDeg), 300.0, kTolNm);
    EXPECT_NEAR(calcNineLoading(p, -50 * kDeg), -300.0, kTolNm);
    EXPECT_NEAR(calcNineLoading(p, 40 * kDeg), 100.0, kTolNm);
    // Loading (th om >= 0) adds c om: 0.049 N m s/deg x 100 deg/s = 4.9 N m.
    EXPECT_NEAR(calcNineTorque(p, 50 * kDeg, 100 * kDeg, none), 304.9, kTolNm);
    EXPECT_NEAR(calcNineTorque(p, -50 * kDeg, -100 * kDeg, none), -304.9, kTolNm);
    // om = 0 counts as loading.
    EXPECT_NEAR(calcNineTorque(p, 50 * kDeg, 0, none), 300.0, kTolNm);
    // Elastic energy is the integral of L: 1/2 2.5 40^2 + 100 x 10 + 1/2 20 10^2
    // N m deg, converted: x pi/180.
    EXPECT_NEAR(calcNineElasticEnergy(p, 50 * kDeg), (2000 + 1000 + 1000) * kDeg, 1e-12);
}

TEST(NineParameter, UnloadingFollowsHysteresisSlopeThenUnloadingCurve) {
    NineParams p = sim3();
    const double c = p.c;
    p.c = 0;  // the elastic paths first; the viscous term is checked below
    // Loaded to 40 deg: anchor (40 deg, 2.5 x 40 = 100 N m).
    HysteresisAnchor a = updateNineAnchor(p, 40 * kDeg, 1.0, {});
    EXPECT_NEAR(a.th, 40 * kDeg, 1e-15);
    EXPECT_NEAR(a.tau, 100.0, kTolNm);
    // Unloading does not move the anchor.
    const HysteresisAnchor b = updateNineAnchor(p, 39 * kDeg, -1.0, a);
    EXPECT_EQ(b.th, a.th);
    EXPECT_EQ(b.tau, a.tau);
    // Hysteresis line 100 - 20 (40 - th) meets U = 1.8 th at
    // th* = 700 / 18.2 = 38.4615... deg (hand value).
    const double thStar = 700.0 / 18.2 * kDeg;
    EXPECT_NEAR(calcNineTorque(p, 39 * kDeg, -1e-3, a), 80.0, kTolNm);         // on the hysteresis line
    EXPECT_NEAR(calcNineTorque(p, thStar, -1e-3, a), 1.8 * 700 / 18.2, 1e-9);  // on both
    EXPECT_NEAR(calcNineTorque(p, 30 * kDeg, -1e-3, a), 54.0, kTolNm);         // on U
    EXPECT_NEAR(calcNineTorque(p, 1 * kDeg, -1e-3, a), 1.8, kTolNm);
    // Viscous term on unloading: c om = 0.049 x (-100) = -4.9 N m.
    const NineParams pc = [&] { NineParams x = p; x.c = c; return x; }();
    EXPECT_NEAR(calcNineTorque(pc, 30 * kDeg, -100 * kDeg, a), 54.0 - 4.9, kTolNm);
    EXPECT_NEAR(calcNineTorque(pc, 39 * kDeg, -100 * kDeg, a), 80.0 - 4.9, kTolNm);
    // The switch from hysteresis line to U found by bisection on the law
    // itself lies at th* (to the bisection's 1e-13 rad).
    const NineParams& q = p;
    double lo = 30 * kDeg, hi = 40 * kDeg;  // at lo the law is on U, at hi above it
    for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
        const double mid = 0.5 * (lo + hi);
        (calcNineTorque(q, mid, -1.0, a) > calcNineUnloading(q, mid) + 1e-12 ? hi : lo) = mid;
    }
    EXPECT_NEAR(0.5 * (lo + hi), thStar, 1e-9);  // 1e-9 rad: the 1e-12 N m switching margin / slope
}

TEST(NineParameter, UnloadingCurveNotThroughOriginSim4) {
    NineParams p = sim4();
    p.c = 0;  // elastic paths only (viscous: see the sim3 test)
    // Anchor at 50 deg on the loading curve (300 N m).
    const HysteresisAnchor a = updateNineAnchor(p, 50 * kDeg, 1.0, {});
    EXPECT_NEAR(a.tau, 300.0, kTolNm);
    // Hysteresis 300 - 20 (50 - th); U = 1.8 (th - 3) below 40 deg,
    // 66.6 + 14 (th - 40) above. At 45 deg: hysteresis 200 > U 136.6.
    EXPECT_NEAR(calcNineUnloading(p, 45 * kDeg), 136.6, kTolNm);
    EXPECT_NEAR(calcNineTorque(p, 45 * kDeg, -1e-3, a), 200.0, kTolNm);
    // They meet on U's first segment: 20 th - 700 = 1.8 th - 5.4 ->
    // th* = 694.6 / 18.2 deg = 38.165 deg.
    const double thStar = 694.6 / 18.2;
    EXPECT_NEAR(calcNineTorque(p, thStar * kDeg, -1e-3, a), 1.8 * (thStar - 3), 1e-9);
    EXPECT_NEAR(calcNineTorque(p, 20 * kDeg, -1e-3, a), 1.8 * 17, kTolNm);
    // Below thu_zero the unloading torque is negative (the curve misses the origin).
    EXPECT_NEAR(calcNineTorque(p, 2 * kDeg, -1e-3, a), -1.8, kTolNm);
    // A new loading condition returns to L (a jump, as the seed describes).
    EXPECT_NEAR(calcNineTorque(p, 20 * kDeg, 1e-3, a), 50.0 + p.c * 1e-3, kTolNm);
}

// The work in (loading 0 -> ta from a fresh anchor) and back (unloading
// ta -> 0 from the anchor a) by the midpoint rule on 400000 intervals.
std::pair<double, double> loopWork(const NineParams& p, double ta, const HysteresisAnchor& a) {
    const int n = 400000;
    double wIn = 0, wBack = 0;
    for (int i = 0; i < n; ++i) {
        const double m = (i + 0.5) * ta / n;
        wIn += calcNineTorque(p, m, 1.0, {}) * ta / n;
        wBack += calcNineTorque(p, m, -1.0, a) * ta / n;
    }
    return {wIn, wBack};
}

TEST(NineParameter, HysteresisLoopDissipatesTheAreaBetweenThePaths) {
    // sim3 without viscosity: load 0 -> 40 deg, unload 40 -> 0 deg.
    NineParams p = sim3();
    p.c = 0;
    const double ta = 40 * kDeg;
    const HysteresisAnchor a{ta, p.kl1 * ta};
    const double thStar = (p.kh * ta - p.kl1 * ta) / (p.kh - p.ku1);
    // Work in: kl ta^2/2. Work back: int_0^th* ku th + int_th*^ta (tau_a - kh (ta - th)).
    const double in = 0.5 * p.kl1 * ta * ta;
    const double back = 0.5 * p.ku1 * thStar * thStar +
                        (a.tau * (ta - thStar) - 0.5 * p.kh * (ta - thStar) * (ta - thStar));
    const auto [wIn, wBack] = loopWork(p, ta, a);
    // Midpoint rule is exact on linear pieces; the kink at th* costs
    // ~ kh h^2 with h = 1.7e-6 rad: < 1e-9 J.
    EXPECT_NEAR(wIn, in, 1e-9);
    EXPECT_NEAR(wBack, back, 1e-9);
    EXPECT_GT(in - back, 0.1);  // J: the loop dissipates (about 6.6 J here)
}

// The power-curve form (unload_power n): below the last peak on its side
// tau = L(th_a) (|th| / |th_a|)^n on unloading and reloading alike; L and
// a moving anchor beyond the peak or on the other side. Hand values on
// sim3's linear loading (2.5 N m/deg) with n = 2: anchor 40 deg / 100 N m;
// at 20 deg 100 (1/2)^2 = 25 N m either way. The loop 0 -> 40 -> 0 deg
// dissipates int L - int L(th_a) (th / th_a)^2 = kl ta^2 (1/2 - 1/3); n = 1
// (the secant of a linear L) dissipates nothing.
TEST(NineParameter, PowerFormUnloadsAndReloadsOnTheCurveBelowThePeak) {
    NineParams p = sim3();
    p.c = 0;
    p.unload_power = 2;
    const HysteresisAnchor a = updateNineAnchor(p, 40 * kDeg, 1.0, {});
    EXPECT_NEAR(a.tau, 100.0, kTolNm);
    EXPECT_NEAR(calcNineTorque(p, 20 * kDeg, -1.0, a), 25.0, kTolNm);  // unloading
    EXPECT_NEAR(calcNineTorque(p, 20 * kDeg, 1.0, a), 25.0, kTolNm);   // reloading: the same curve
    const HysteresisAnchor below = updateNineAnchor(p, 30 * kDeg, 1.0, a);
    EXPECT_EQ(below.th, a.th);                                         // reloading below the peak leaves the anchor
    EXPECT_NEAR(calcNineTorque(p, 45 * kDeg, 1.0, a), 112.5, kTolNm);  // beyond the peak: L
    EXPECT_NEAR(updateNineAnchor(p, 45 * kDeg, 1.0, a).th, 45 * kDeg, 1e-15);
    EXPECT_NEAR(calcNineTorque(p, -10 * kDeg, -1.0, a), -25.0, kTolNm);  // the other side: L
    EXPECT_NEAR(updateNineAnchor(p, -10 * kDeg, -1.0, a).th, -10 * kDeg, 1e-15);
    // The viscous term adds as in the line form.
    NineParams pc = p;
    pc.c = 0.049 / kDeg;
    EXPECT_NEAR(calcNineTorque(pc, 20 * kDeg, -100 * kDeg, a), 25.0 - 4.9, kTolNm);
    // Loop work by the midpoint rule (smooth integrand: error ~ h^2, < 1e-9 J).
    const double ta = 40 * kDeg;
    for (const double n : {2.0, 1.0}) {
        p.unload_power = n;
        const auto [wIn, wBack] = loopWork(p, ta, a);
        EXPECT_NEAR(wIn - wBack, p.kl1 * ta * ta * (0.5 - 1.0 / (n + 1)), 1e-9) << "n " << n;
    }
}

TEST(NineParameter, OddSymmetry) {
    // tau(-th, -om; mirrored anchor) = -tau(th, om; anchor), for every law
    // branch (loading, hysteresis, unloading, no anchor on this side).
    for (const NineParams& p : {sim1(), sim2(), sim3(), sim4()})
        for (double th : {-1.2, -0.7, -0.3, -0.01, 0.0, 0.02, 0.4, 0.69, 0.75, 1.1})
            for (double om : {-5.0, -0.1, 0.0, 0.3, 8.0})
                for (double ath : {-0.9, 0.0, 0.5, 0.8, 1.2}) {
                    const HysteresisAnchor a{ath, calcNineLoading(p, ath)};
                    const HysteresisAnchor am{-ath, -a.tau};
                    const double t1 = calcNineTorque(p, th, om, a);
                    const double t2 = calcNineTorque(p, -th, -om, am);
                    // Exactly mirrored arithmetic: equal up to sign.
                    EXPECT_NEAR(t2, -t1, 1e-12 * (1 + std::abs(t1)))
                        << "th " << th << " om " << om << " anchor " << ath;
                }
}

TEST(NineParameter, Sim1IsElasticAndPathIndependent) {
    const NineParams p = sim1();
    const double k = 4.6 / kDeg;
    // Whatever the direction and the history, tau = k th (to round-off).
    for (double th : {-1.3, -0.5, 0.0, 0.2, 0.7, 1.5})
        for (double om : {-3.0, 0.0, 3.0})
            for (double ath : {-1.0, 0.3, 0.9, 1.6}) {
                const HysteresisAnchor a = updateNineAnchor(p, ath, 1.0, {});
                EXPECT_NEAR(calcNineTorque(p, th, om, a), k * th, 1e-10 * (1 + k * std::abs(th)));
            }
    // Work along a wandering closed path th(s) = 0.6 sin s + 0.5 sin 3s
    // (many load/unload reversals, through 0 and beyond the 40 deg break),
    // with the anchor updated after each step as the builder does: zero.
    // And the work from 0 to any point equals the elastic energy k th^2/2.
    HysteresisAnchor a{};
    double work = 0, th = 0;
    const int n = 200000;
    double worst = 0;
    for (int i = 0; i < n; ++i) {
        const double s0 = 2 * M_PI * i / n, s1 = 2 * M_PI * (i + 1) / n, sm = 0.5 * (s0 + s1);
        const double th1 = 0.6 * std::sin(s1) + 0.5 * std::sin(3 * s1);
        const double thm = 0.6 * std::sin(sm) + 0.5 * std::sin(3 * sm);
        const double om = 0.6 * std::cos(sm) + 1.5 * std::cos(3 * sm);
        work += calcNineTorque(p, thm, om, a) * (th1 - th);
        th = th1;
        a = updateNineAnchor(p, th, om, a);
        worst = std::max(worst, std::abs(work - calcNineElasticEnergy(p, th)));
    }
    // Midpoint rule on a smooth periodic path: error ~ k (dth)^3 per panel,
    // summed < 1e-9 J; elastic energy ~ 180 J at 1.1 rad.
    EXPECT_NEAR(work, 0.0, 1e-8);
    EXPECT_LT(worst, 1e-6);
}

// ----------------------------------------------- damped single degree of freedom

namespace {
// I th'' + c th' + k th = 0, th(0) = th0, th'(0) = om0, underdamped:
// th = exp(-z wn t) (th0 cos wd t + (om0 + z wn th0)/wd sin wd t).
double dampedClosedForm(double I, double c, double k, double th0, double om0, double t) {
    const double wn = std::sqrt(k / I), z = c / (2 * std::sqrt(k * I)), wd = wn * std::sqrt(1 - z * z);
    return std::exp(-z * wn * t) * (th0 * std::cos(wd * t) + (om0 + z * wn * th0) / wd * std::sin(wd * t));
}
}  // namespace

TEST(DampedSingleDof, NineParameterLinearWithViscousMatchesClosedForm) {
    // The head on its condyles (I = 0.0276 kg m^2) with sim1's linear
    // 4.6 N m/deg and sim2's damping 0.049 N m s/deg: wn = 97.7 rad/s,
    // zeta = 0.52 (several visible oscillations).
    NineParams p = sim1();
    p.c = 0.049 / kDeg;
    const double k = p.kl1, c = p.c, I = kHeadI;
    HysteresisAnchor a{};
    // tau evaluated with the anchor of the step start, updated after each
    // step (as the Simbody builder's auto-update discrete variable does).
    const Rotor r{I, [&](double th, double om) { return calcNineTorque(p, th, om, a); }, 0};
    double th = 0.3, om = -2.0, worst = 0;
    const double h = 1e-5;
    for (int i = 1; i <= 30000; ++i) {  // 0.3 s, ~ 4.7 periods
        r.step(th, om, h);
        a = updateNineAnchor(p, th, om, a);
        worst = std::max(worst, std::abs(th - dampedClosedForm(I, c, k, 0.3, -2.0, i * h)));
    }
    // RK4 global error ~ t wn^5 h^4 th0 / 120 ~ 1e-12 rad; 1e-9 rad leaves
    // room for round-off over 3e4 steps and nothing for a wrong law.
    EXPECT_LT(worst, 1e-9);
}

TEST(DampedSingleDof, AtbLinearWithViscousMatchesClosedForm) {
    // Seed 001 Table I 572 HN spring and viscous coefficients, no friction
    // or stop: k = 226.6 N m/rad, c = 0.971 N m s/rad: zeta = 0.19.
    AtbFlexureParams p = atb572HN();
    p.f = 0;
    p.th_stop = 1e9;
    const double I = kHeadI;
    const Rotor r{I, [&](double th, double om) { return calcAtbFlexureTorque(p, th, om); }, 0};
    double th = 0.0, om = 5.0, worst = 0;
    const double h = 1e-5;
    for (int i = 1; i <= 50000; ++i) {
        r.step(th, om, h);
        worst = std::max(worst, std::abs(th - dampedClosedForm(I, p.c, p.k1, 0.0, 5.0, i * h)));
    }
    EXPECT_LT(worst, 1e-9);  // as above
}

TEST(LawParamInfo, KnownTypesAndUnknownType) {
    EXPECT_EQ(lawParamInfo("nine_parameter").size(), 10u);  // seed 003's nine and the power-curve form's exponent
    EXPECT_EQ(lawParamInfo("atb_flexure").size(), 9u);
    EXPECT_THROW(lawParamInfo("maxwell"), std::invalid_argument);
}
