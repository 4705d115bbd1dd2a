// The vestibular drive (model/muscle_hill.h): its chain against the closed
// forms of n equal first-order lags, and a "head" of a one-body Simbody
// system pushed by a constant force, whose muscle's excitation and
// activation through SpatialParts must be the chain's step response and
// its first-order activation in closed form.
//
// Closed forms (n lags of theta = tau_v / n, states 0 at t = 0, P(n, x) the
// regularized lower gamma function; the first lag acts on the velocity, so
// the signal is the acceleration through all n lags):
//   constant acceleration A from t = 0 (v = A t):   y_v(t) = |A| P(n, t / theta)
//   acceleration growing as j t (v = j t^2 / 2):    y_v(t) = j (t P(n, t/theta) - n theta P(n + 1, t/theta))
// whatever the direction of the (fixed-direction) acceleration: the drive
// senses its magnitude.
// Project headers first (glibc's si_value macro, see test_biosid_energy.cpp).
#include "model/builder_spatial.h"
#include "model/muscle_hill.h"
#include "model/spec.h"
#include "common/erlang_chain.h"
#include "common/one_muscle_spec.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <array>
#include <cmath>
#include <functional>
#include <vector>

namespace neckval {
namespace {

using testing::chainRamp;
using testing::chainStep;

using Vel = std::function<std::array<double, 3>(double)>;

// The chain of calcVestibularRates by classical RK4 at a fixed step h for a
// head velocity v(t); the signal calcVestibularSignal at each of `times`.
std::vector<double> integrateChain(const VestibularParams& p, const Vel& v, const std::vector<double>& times,
                                   double h) {
    const size_t n = static_cast<size_t>(countVestibularStates(p));
    std::vector<double> y(n, 0.0), k1(n), k2(n), k3(n), k4(n), tmp(n), out;
    double t = 0;
    for (double tEnd : times) {
        while (t < tEnd - 1e-15) {
            const double dt = std::min(h, tEnd - t);
            calcVestibularRates(p, v(t).data(), y.data(), k1.data());
            for (size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * dt * k1[i];
            calcVestibularRates(p, v(t + 0.5 * dt).data(), tmp.data(), k2.data());
            for (size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * dt * k2[i];
            calcVestibularRates(p, v(t + 0.5 * dt).data(), tmp.data(), k3.data());
            for (size_t i = 0; i < n; ++i) tmp[i] = y[i] + dt * k3[i];
            calcVestibularRates(p, v(t + dt).data(), tmp.data(), k4.data());
            for (size_t i = 0; i < n; ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
            t += dt;
        }
        out.push_back(calcVestibularSignal(p, v(t).data(), y.data()));
    }
    return out;
}

// A step of acceleration (5 m/s^2) along x, along -y and along a diagonal:
// the gamma CDF times 5, for n = 1, 4 and 8 and the published 13 ms mean
// latency. RK4 at 2 us on lags of >= 1.6 ms: local error ~ (h/theta)^5 ~ 3e-16
// per step of a signal of order 5 m/s^2; tolerance 1e-8 m/s^2. One stage
// too many or too few, a latency 4 % off or the velocity fed in place of
// the acceleration misses by more than 0.01 m/s^2 at one of these times.
TEST(VestibularDrive, ConstantAccelerationGivesTheGammaCdfWhateverItsDirection) {
    const std::vector<double> times = {0.003, 0.0065, 0.013, 0.02, 0.05};
    const double A = 5.0;
    const std::array<std::array<double, 3>, 3> dirs = {{{1, 0, 0}, {0, -1, 0}, {0.6, 0, -0.8}}};
    for (int n : {1, 4, 8}) {
        for (const auto& e : dirs) {
            VestibularParams p;
            p.gain = 1, p.delay = 0.013, p.stages = n;
            const auto y = integrateChain(
                p, [&](double t) { return std::array<double, 3>{A * t * e[0], A * t * e[1], A * t * e[2]}; }, times,
                2e-6);
            for (size_t k = 0; k < times.size(); ++k)
                EXPECT_NEAR(y[k], A * chainStep(n, 0.013, times[k]), 1e-8) << "n " << n << ", t " << times[k];
        }
    }
}

// An acceleration growing as j t (j = 400 m/s^3): the ramp's closed form;
// past 5 tau_v the ramp delayed by exactly tau_v (13 ms). Same RK4; the
// signal reaches 20 m/s^2, tolerance 1e-7 m/s^2.
TEST(VestibularDrive, RampOfAccelerationLagsByTheLatency) {
    VestibularParams p;
    p.gain = 1, p.delay = 0.013, p.stages = 4;
    const double j = 400;
    const std::vector<double> times = {0.005, 0.013, 0.03, 0.065, 0.1};
    const auto y = integrateChain(
        p, [&](double t) { return std::array<double, 3>{0, 0, -0.5 * j * t * t}; }, times, 2e-6);
    for (size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(y[k], j * chainRamp(4, 0.013, times[k]), 1e-7) << times[k];
    EXPECT_NEAR(y.back(), j * (0.1 - 0.013), 1e-3);
}

TEST(VestibularDrive, ExcitationIsTheGainTimesTheExcessOverTheThreshold) {
    VestibularParams p;
    p.gain = 0.01;  // s^2/m
    EXPECT_DOUBLE_EQ(calcVestibularExcitation(p, 20.0), 0.2);
    p.threshold = 5;  // m/s^2
    EXPECT_NEAR(calcVestibularExcitation(p, 20.0), 0.15, 1e-15);
    EXPECT_DOUBLE_EQ(calcVestibularExcitation(p, 3.0), 0.0);
}

// One "head" (1 kg) on a slider along x, pushed by a constant force F from
// t = 0 (no gravity; the muscle's sigma_max and passive k are 0, so it
// carries no force and the motion is exactly a = F / m), its muscle from a
// body welded to ground. With bracing b, no reflex step within the run and
// gain g_v: u(t) = b + g_v (F / m) P(4, t / theta),
//   a(t) = b + g_v (F / m) int_0^t exp(-(t - s)/tau_act) P(4, s/theta) ds / tau_act
// (u rises from b, so the activation branch, tau_act = 15 ms), the integral
// by composite Simpson on 4000 intervals (error < 1e-12).
struct PushedHead : testing::OneMuscleRig {
    // steady: instead of the force, the head slides at this constant speed
    // from t = 0 (prescribed), so it never accelerates.
    PushedHead(double F, double gain, double bracing, double steady = 0) {
        if (steady != 0) {
            SimTK::Motion::Steady(slider, steady);
        } else {
            SimTK::Force::ConstantForce(forces, slider, SimTK::Vec3(0), SimTK::Vec3(F, 0, 0));
        }
        ModelSpec spec = testing::makeOneMuscleSpec(
            "pushed-head", "A", "head", 0, bracing,
            {{"vestibular_gain", gain}, {"vestibular_delay", 0.013}, {"vestibular_stages", 4}});
        spec.params["head.com"] = spec.params.at("muscle.m.origin");  // the sensor at the head's origin
        build(spec, "A", "head");
    }
};

double predictedActivation(double b, double g, double A, double t) {
    return testing::activationAbove(
        b, 0.015, [&](double s) { return g * A * chainStep(4, 0.013, s); }, t);
}

TEST(VestibularDrive, HeadPushedByAConstantForce) {
    const double b = 0.05, g = 0.02, A = 10.0;  // s^2/m, m/s^2 (F = 10 N on 1 kg): the drive adds up to 0.2
    for (const double F : {A, -A}) {
        PushedHead m(F, g, b);
        SimTK::State s = m.sys.getDefaultState();
        SimTK::RungeKuttaMersonIntegrator integ(m.sys);
        integ.setAccuracy(1e-10);
        integ.initialize(s);
        ASSERT_EQ(integ.getState().getNZ(), 1 + 3 + 3) << "one activation, the velocity lag (3) and three stages";
        for (double t : {0.005, 0.013, 0.03, 0.08}) {
            for (int tries = 0; integ.getTime() < t - 1e-14 && tries < 100; ++tries) integ.stepTo(t);
            const SimTK::State& st = integ.getState();
            m.sys.realize(st, SimTK::Stage::Velocity);
            // 1e-7 (dimensionless, of order 0.1): RK-Merson at 1e-10. A gain
            // or a latency 1 % off misses by more than 1e-4 at 13 ms.
            EXPECT_NEAR(m.parts->calcMuscleExcitation(st, "m"), b + g * A * chainStep(4, 0.013, t), 1e-7) << t;
            EXPECT_NEAR(st.getZ()[0], predictedActivation(b, g, A, t), 1e-7) << "t " << t;
        }
        // Not vacuous: by 80 ms the drive has added almost all of g A = 0.2.
        EXPECT_GT(m.parts->calcMuscleExcitation(integ.getState(), "m"), b + 0.19);
    }
}

// The drive's zero is the head's velocity at t = 0: a head that slides at a
// steady 3 m/s from the start (prescribed) never accelerates, so the drive
// stays silent (were the chain's zero the velocity 0, it would see a 3 m/s
// step: a signal of 3 / theta = 923 m/s^2 at first).
TEST(VestibularDrive, SteadyMotionFromTheStartIsNotSensed) {
    PushedHead m(0, 0.02, 0.05, 3.0);
    SimTK::State s = m.sys.getDefaultState();
    SimTK::RungeKuttaMersonIntegrator integ(m.sys);
    integ.setAccuracy(1e-10);
    integ.initialize(s);
    for (int tries = 0; integ.getTime() < 0.03 - 1e-14 && tries < 100; ++tries) integ.stepTo(0.03);
    ASSERT_NEAR(integ.getTime(), 0.03, 1e-12);
    m.sys.realize(integ.getState(), SimTK::Stage::Velocity);
    EXPECT_NEAR(integ.getState().getU()[0], 3.0, 1e-12) << "the head slides (not vacuous)";
    EXPECT_NEAR(m.parts->calcMuscleExcitation(integ.getState(), "m"), 0.05, 1e-9);
}

// Gain 0 allocates no states: the model's states are the ones it had before
// the drive existed (so every result stays bit-identical).
TEST(VestibularDrive, GainZeroAddsNoStates) {
    PushedHead m(1.0, 0.0, 0.05);
    EXPECT_EQ(m.sys.getDefaultState().getNZ(), 1);
}

}  // namespace
}  // namespace neckval
