// The stretch reflex (model/muscle_hill.h): its Erlang delay chain against
// the closed forms of a chain of n equal first-order lags, and one muscle
// of a two-body Simbody system stretched at constant speed, whose
// excitation and activation through SpatialParts must be the chain's ramp
// response and its first-order activation in closed form.
//
// Closed forms (chain of n lags of theta = tau_s / n each, y(0) = 0,
// P(n, x) = 1 - exp(-x) sum_{k<n} x^k / k!, the regularized lower gamma
// function, x = t / theta):
//   unit step input:  y_n(t) = P(n, t / theta)              (the gamma CDF)
//   ramp input r t:   y_n(t) = r (t P(n, t/theta) - n theta P(n + 1, t/theta)),
// whose derivative is r times the step response and whose asymptote is
// r (t - tau_s): the chain delays a ramp by exactly its mean latency.
// Project headers first (glibc's si_value macro, see test_biosid_energy.cpp).
#include "model/builder_spatial.h"
#include "model/muscle_hill.h"
#include "model/spec.h"
#include "common/erlang_chain.h"
#include "common/one_muscle_spec.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>
#include <functional>
#include <vector>

namespace neckval {
namespace {

using testing::chainRamp;
using testing::chainStep;

// The chain of calcDelayChainRates integrated by classical RK4 at a fixed
// step h for an input x(t); returns y_n at each of `times`.
std::vector<double> integrateChain(const StretchReflexParams& r, const std::function<double(double)>& x,
                                   const std::vector<double>& times, double h) {
    const size_t n = static_cast<size_t>(r.stages);
    std::vector<double> y(n, 0.0), k1(n), k2(n), k3(n), k4(n), tmp(n), out;
    double t = 0;
    for (double tEnd : times) {
        while (t < tEnd - 1e-15) {
            const double dt = std::min(h, tEnd - t);
            calcDelayChainRates(r, x(t), y.data(), k1.data());
            for (size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * dt * k1[i];
            calcDelayChainRates(r, x(t + 0.5 * dt), tmp.data(), k2.data());
            for (size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * dt * k2[i];
            calcDelayChainRates(r, x(t + 0.5 * dt), tmp.data(), k3.data());
            for (size_t i = 0; i < n; ++i) tmp[i] = y[i] + dt * k3[i];
            calcDelayChainRates(r, x(t + dt), tmp.data(), k4.data());
            for (size_t i = 0; i < n; ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
            t += dt;
        }
        out.push_back(y.back());
    }
    return out;
}

// Step response: the gamma CDF for n = 1 (the exponential), 4 (the model's)
// and 8, latency 25 ms. RK4 at h = 10 us on lags of >= 3.1 ms: local error
// ~ (h / theta)^5 ~ 3e-14 per step; tolerance 1e-9 (dimensionless, of a unit
// step). A chain with one stage too many or too few, or a latency 4 % off,
// differs from the CDF by more than 1e-3 at 5 ms or at t = tau_s.
TEST(StretchReflex, DelayChainStepResponseIsTheGammaCdf) {
    const std::vector<double> times = {0.005, 0.0125, 0.025, 0.04, 0.075};
    for (int n : {1, 4, 8}) {
        StretchReflexParams r;
        r.gain = 1, r.delay = 0.025, r.stages = n;
        const auto y = integrateChain(
            r, [](double) { return 1.0; }, times, 1e-5);
        for (size_t k = 0; k < times.size(); ++k)
            EXPECT_NEAR(y[k], chainStep(n, 0.025, times[k]), 1e-9) << "n " << n << ", t " << times[k];
        // The CDF at the mean: 1 - e^-1 for n = 1; 0.5665 for n = 4 (P(4, 4)).
        if (n == 4) {
            EXPECT_NEAR(chainStep(4, 0.025, 0.025), 0.566529879, 1e-8);
        }
    }
}

// Ramp response (a muscle lengthening at a constant rate, 2 optimal lengths
// per second): the closed form above, and past 5 tau_s the ramp delayed by
// exactly tau_s = 25 ms (the remainder n theta P(n + 1) - t (1 - P(n)) is
// below 2e-5 of the ramp's value there for n = 4). Same RK4 and tolerance
// (1e-9 of a stretch of order 0.1).
TEST(StretchReflex, DelayChainRampResponseLagsTheRampByTheLatency) {
    StretchReflexParams r;
    r.gain = 1, r.delay = 0.025, r.stages = 4;
    const double rate = 2.0;  // 1/s
    const std::vector<double> times = {0.01, 0.025, 0.05, 0.125, 0.2};
    const auto y = integrateChain(
        r, [&](double t) { return rate * t; }, times, 1e-5);
    for (size_t k = 0; k < times.size(); ++k)
        EXPECT_NEAR(y[k], rate * chainRamp(4, 0.025, times[k]), 1e-9) << "t " << times[k];
    EXPECT_NEAR(y.back(), rate * (0.2 - 0.025), 1e-5);  // the delayed ramp
}

// The excitation: open loop plus gain x the delayed stretch, rectified
// (a shortening muscle gets none) and clipped to [0, 1].
TEST(StretchReflex, ExcitationAddsTheRectifiedDelayedStretchAndClips) {
    StretchReflexParams r;
    r.gain = 3;
    EXPECT_DOUBLE_EQ(calcReflexExcitation(r, 0.05, 0.1), 0.35);
    EXPECT_DOUBLE_EQ(calcReflexExcitation(r, 0.05, -0.1), 0.05);
    EXPECT_DOUBLE_EQ(calcReflexExcitation(r, 0.8, 0.2), 1.0);
    r.threshold = 0.04;  // silent below 4 % stretch, gain x the excess above it
    EXPECT_DOUBLE_EQ(calcReflexExcitation(r, 0.05, 0.03), 0.05);
    EXPECT_NEAR(calcReflexExcitation(r, 0.05, 0.1), 0.05 + 3 * 0.06, 1e-15);
    r.gain = 0;
    EXPECT_DOUBLE_EQ(calcReflexExcitation(r, 0.3, 0.5), 0.3);
}

// One muscle through Simbody: its origin on a body welded to ground, its
// insertion on a body that slides along x at a prescribed constant speed v
// (Motion::Steady), so L(t) = L_0 + v t and the stretch is v t / L_opt with
// L_opt = L_0 = 0.1 m (the rest length: the default state's). With bracing
// b, no reflex step within the run (onset 10 s) and gain g:
//   u(t) = b + g v / L_opt ramp_n(t)              (chainRamp above),
//   a(t) = b + g v / L_opt int_0^t exp(-(t - s)/tau_act) ramp_n(s) ds / tau_act
// while u >= a (u rises from b, so a follows on the activation branch,
// tau_act = 15 ms); the integral by composite Simpson on 4000 intervals of
// the closed-form integrand (error < 1e-12). Shortening (v < 0): no
// stretch reflex, a = u = b throughout.
struct SlidingMuscle : testing::OneMuscleRig {
    SlidingMuscle(double v, double gain, double bracing) {
        SimTK::Motion::Steady(slider, v);
        build(testing::makeOneMuscleSpec("sliding-muscle", "A", "B", 0.61e6, bracing,
                                         {{"stretch_gain", gain}, {"stretch_delay", 0.025}, {"stretch_stages", 4}}),
              "A", "B");
    }
};

double predictedActivation(double b, double g, double rate, double t) {
    return testing::activationAbove(
        b, 0.015, [&](double s) { return g * rate * chainRamp(4, 0.025, s); }, t);
}

TEST(StretchReflex, SingleMuscleStretchedAtConstantSpeed) {
    const double v = 0.2, L0 = 0.1, b = 0.05, g = 2.0, rate = v / L0;  // rate 2 optimal lengths per second
    for (const double speed : {v, -v}) {
        SlidingMuscle m(speed, g, b);
        SimTK::State s = m.sys.getDefaultState();
        m.sys.realize(s, SimTK::Stage::Velocity);
        SimTK::RungeKuttaMersonIntegrator integ(m.sys);
        integ.setAccuracy(1e-10);
        integ.initialize(s);
        ASSERT_EQ(integ.getState().getNZ(), 1 + 4) << "one activation and four delay stages";
        for (double t : {0.01, 0.025, 0.05, 0.1}) {
            for (int tries = 0; integ.getTime() < t - 1e-14 && tries < 100; ++tries) integ.stepTo(t);
            const SimTK::State& st = integ.getState();
            m.sys.realize(st, SimTK::Stage::Velocity);
            const double a = st.getZ()[0];
            const double u = m.parts->calcMuscleExcitation(st, "m");
            // 1e-7 (excitation and activation are dimensionless, of order
            // 0.1): RK-Merson at 1e-10 on states of order 0.1-1. A gain or a
            // latency 1 % off misses by more than 1e-4 at 50 ms.
            if (speed > 0) {
                EXPECT_NEAR(u, b + g * rate * chainRamp(4, 0.025, t), 1e-7) << "t " << t;
                EXPECT_NEAR(a, predictedActivation(b, g, rate, t), 1e-7) << "t " << t;
            } else {
                EXPECT_NEAR(u, b, 1e-12) << "a shortening muscle gets no stretch reflex, t " << t;
                EXPECT_NEAR(a, b, 1e-9) << "t " << t;
            }
        }
        if (speed > 0) {  // not vacuous: at 100 ms the reflex has added 0.27 of excitation
            EXPECT_GT(m.parts->calcMuscleExcitation(integ.getState(), "m"), b + 0.25);
        }
    }
}

// Gain 0 allocates no delay stages: the model's states are the ones it had
// before the stretch reflex existed (so every result stays bit-identical).
TEST(StretchReflex, GainZeroAddsNoStates) {
    SlidingMuscle m(0.2, 0.0, 0.05);
    EXPECT_EQ(m.sys.getDefaultState().getNZ(), 1);
}

}  // namespace
}  // namespace neckval
