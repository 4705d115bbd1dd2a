// rotational_stop (model/force_laws.h), a unilateral contact between two
// bodies on their relative rotation, against closed forms not on the
// builder's path. The model is written inline: a rigid bob on a pin about z
// (I = Izz + m d^2 = 0.01 + 2 * 0.5^2 = 0.51 kg m^2 about the pin), no law
// on the pin; the stop acts between the bob and the base about z.
//  - Elastic (h = 0), no gravity, the bob spun at om0 from 0 toward the stop
//    angle th_c: it reaches th_c at th_c / om0, penetrates om0 sqrt(I / k),
//    stays in contact pi sqrt(I / k) (half a period of the contact spring)
//    and leaves at -om0.
//  - Damped (h > 0): the energy balance, kinetic energy before = after +
//    the dissipated work (the integral of EnergyBreakdown::dissipation_power).
//  - Static: gravity along +y puts a moment m g d cos th on the bob; the
//    static equilibrium (model/equilibrium.h) is where the stop's k (th -
//    th_c) equals it, solved here by bisection.
// Project headers first: glibc <signal.h> defines the macro si_value.
#include "io/spec_io.h"
#include "model/builder.h"
#include "model/drive.h"
#include "model/force_laws.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace neckval {
namespace {

std::string q(const std::string& v, const char* unit) {
    return "{ value = " + v + ", unit = \"" + unit + "\", kind = \"assumed\", source = \"test\" }\n";
}

std::string pinBody(const std::string& name, const std::string& parent, const std::string& joint, double mass,
                    double com_x, double izz, double q0 = 0) {
    const std::string zero3 = "[0, 0, 0]";
    return "[[body]]\nname = \"" + name + "\"\nparent = \"" + parent + "\"\njoint = \"pin\"\njoint_name = \"" + joint +
           "\"\nmass = " + q(std::to_string(mass), "kg") + "com = " + q("[" + std::to_string(com_x) + ", 0, 0]", "m") +
           "inertia = " + q(std::to_string(izz), "kg m^2") + "p_parent = " + q(zero3, "m") + "p_child = " + q(zero3, "m") +
           "q0 = " + q(std::to_string(q0), "rad");
}

// The bob (pin angle q0 at rest: the law's angle is q - q0) and the stop
// (stop_angle th_c rad, stop_k k, stop_h h), gravity g along +y.
std::string stopModel(double th_c, double k, double h, double g, bool equilibrium = false, double q0 = 0) {
    return std::string(
               "[model]\nid = \"stop-bob\"\ntitle = \"a bob against a rotational stop\"\n"
               "frame = \"planar, rotation about z\"\ngravity = ") +
           q("[0, " + std::to_string(g) + ", 0]", "m/s^2") + pinBody("base", "ground", "B", 1, 0, 1) +
           pinBody("bob", "base", "J", 2, 0.5, 0.01, q0) +
           "\n[[law]]\nname = \"stop\"\ntype = \"rotational_stop\"\nbody = \"bob\"\nrelative_to = \"base\"\naxis = \"z\"\n"
           "stop_angle = " +
           q(std::to_string(th_c), "rad") + "stop_k = " + q(std::to_string(k), "N m/rad") + "stop_h = " + q(std::to_string(h), "s/rad") +
           (equilibrium ? "\n[initial_state]\nequilibrium = " + q("1", "1") : "");
}

ModelSpec load(const std::string& toml) {
    const std::string path = (std::filesystem::temp_directory_path() / "neckval_stop_bob.toml").string();
    std::ofstream(path) << toml;
    const ModelSpec spec = loadModel(path);
    std::filesystem::remove(path);
    return spec;
}

const double kI = 0.51, kK = 51.0;  // kg m^2, N m/rad: sqrt(I / k) = 0.1 s
const BaseDrive kStill({0.0, 5.0}, {0.0, 0.0}, 1.0, 0.0, 1.0, 0.0);

ChannelSpec angleChannel() {
    ChannelSpec ch;
    ch.name = "bob_angle";
    ch.quantity = "joint_angle";
    ch.joint = "J";
    return ch;
}
ChannelSpec speedChannel() {
    ChannelSpec w;
    w.name = "bob_speed";
    w.quantity = "angular_velocity";
    w.body = "bob";
    w.relative_to = "base";
    return w;
}

TEST(RotationalStop, TorqueIsUnilateralAndContinuousAtContact) {
    const RotationalStopParams p{0.2, 100.0, 0.5};
    EXPECT_EQ(calcRotationalStopTorque(p, 0.19, 5.0), 0.0);                 // open
    EXPECT_NEAR(calcRotationalStopTorque(p, 0.2 + 1e-9, 50.0), 0.0, 1e-5);  // no jump at closing (k e (1 + h om))
    EXPECT_NEAR(calcRotationalStopTorque(p, 0.3, 2.0), 100 * 0.1 * (1 + 1.0), 1e-12);
    EXPECT_EQ(calcRotationalStopTorque(p, 0.3, -3.0), 0.0);  // 1 + h om < 0: it lets go, never pulls
    EXPECT_NEAR(calcRotationalStopElasticEnergy(p, 0.3), 0.5 * 100 * 0.01, 1e-12);
    EXPECT_EQ(calcRotationalStopElasticEnergy(p, 0.1), 0.0);
}

TEST(RotationalStop, ElasticImpactPenetratesAndReboundsAsTheClosedForm) {
    const double th_c = 0.1, om0 = 1.0, T = std::sqrt(kI / kK);  // contact at 0.1 s, half period pi T
    SimbodyModel model(load(stopModel(th_c, kK, 0.0, 0.0)), kStill);
    SimTK::State s0 = model.makeInitialState();
    model.getSystem().getMatterSubsystem().getMobilizedBody(SimTK::MobilizedBodyIndex(2)).setOneU(s0, 0, om0);
    SimTK::RungeKuttaMersonIntegrator integ(model.getSystem());
    integ.setAccuracy(1e-10);
    integ.initialize(s0);
    auto at = [&](double t) {
        for (int tries = 0; integ.getTime() < t - 1e-14 && tries < 20; ++tries) integ.stepTo(t);
        return std::make_pair(model.calcChannel(integ.getState(), angleChannel()), model.calcChannel(integ.getState(), speedChannel()));
    };
    const double t1 = th_c / om0;
    // 1e-6 rad, rad/s: the integrator at 1e-10 (the contact's kink at
    // closing costs it a few short steps); a stiffness 1 % off moves the
    // penetration by 5e-4 rad.
    auto [th_mid, om_mid] = at(t1 + M_PI * T / 2);
    EXPECT_NEAR(th_mid, th_c + om0 * T, 1e-6);  // deepest: 0.2 rad
    EXPECT_NEAR(om_mid, 0.0, 1e-6);
    auto [th_out, om_out] = at(t1 + M_PI * T);
    EXPECT_NEAR(th_out, th_c, 1e-6);  // leaves the stop ...
    EXPECT_NEAR(om_out, -om0, 1e-6);  // ... at the speed it came
    auto [th_free, om_free] = at(t1 + M_PI * T + 0.05);
    EXPECT_NEAR(th_free, th_c - 0.05 * om0, 1e-6);  // and coasts: open, no torque
    EXPECT_NEAR(om_free, -om0, 1e-6);
}

TEST(RotationalStop, DampedImpactLosesWhatTheDissipationCounts) {
    const double th_c = 0.1, om0 = 1.0, h = 0.5;
    SimbodyModel model(load(stopModel(th_c, kK, h, 0.0)), kStill);
    SimTK::State s0 = model.makeInitialState();
    model.getSystem().getMatterSubsystem().getMobilizedBody(SimTK::MobilizedBodyIndex(2)).setOneU(s0, 0, om0);
    SimTK::RungeKuttaMersonIntegrator integ(model.getSystem());
    integ.setAccuracy(1e-10);
    integ.initialize(s0);
    auto energy = [&] {
        SimTK::State s = integ.getState();
        model.getSystem().realize(s, SimTK::Stage::Acceleration);
        return model.calcEnergy(s);
    };
    const double E0 = energy().kinetic;
    EXPECT_NEAR(E0, 0.5 * kI * om0 * om0, 1e-12);
    double dissipated = 0, pPrev = 0;
    const double dt = 2e-5;
    for (int i = 1; i <= 25000; ++i) {  // 0.5 s: contact from 0.1 to < 0.42 s
        for (int tries = 0; integ.getTime() < i * dt - 1e-14 && tries < 20; ++tries) integ.stepTo(i * dt);
        const double p = energy().dissipation_power;
        dissipated += 0.5 * (p + pPrev) * dt;
        pPrev = p;
    }
    const EnergyBreakdown e = energy();
    const double om1 = model.calcChannel(integ.getState(), speedChannel());
    EXPECT_EQ(e.elastic, 0.0);    // the stop is open again
    EXPECT_LT(om1, -0.5 * om0);   // it came back ...
    EXPECT_GT(om1, -0.99 * om0);  // ... slower (h om0 = 0.5 at closing)
    // 1e-6 J of 0.255 J: the trapezoid over 20 us steps of a power that
    // varies on the 0.1 s contact scale errs by ~1e-8 J; a dissipation
    // counted twice or not at all misses by the loss itself (> 0.01 J).
    EXPECT_GT(E0 - e.kinetic, 0.01);
    EXPECT_NEAR(e.kinetic + dissipated, E0, 1e-6);
}

TEST(RotationalStop, StaticDeflectionUnderGravityIsMomentOverStiffness) {
    // m g d = 2 * 9.81 * 0.5 = 9.81 N m at th = 0; k = 200 N m/rad, the stop
    // closing at the pin angle 0.1 rad: k (th - 0.1) = m g d cos th, solved
    // by bisection (about 0.148 rad). The bob's rest pose (q0) is 0.12 rad,
    // inside the contact, so Newton starts where the stop has a stiffness;
    // the law's angle is q - q0, its stop_angle -0.02 rad.
    const double th_c = 0.1, k = 200.0, mgd = 2 * 9.81 * 0.5;
    double lo = th_c, hi = th_c + mgd / k + 0.01;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (k * (mid - th_c) > mgd * std::cos(mid) ? hi : lo) = mid;
    }
    SimbodyModel model(load(stopModel(th_c - 0.12, k, 0.2, 9.81, true, 0.12)), kStill);
    ASSERT_NE(model.getEquilibriumReport(), nullptr);
    SimTK::State s = model.makeInitialState();
    model.getSystem().realize(s, SimTK::Stage::Acceleration);
    const double th = model.calcChannel(s, angleChannel());
    // 1e-9 rad: Newton converges to the residual 1e-12 N m / k; the small-angle
    // e = m g d / k (0.0491) is 1.2e-3 rad off, a stop acting the other way
    // leaves the bob at -pi/2.
    EXPECT_NEAR(th, 0.5 * (lo + hi), 1e-9);
    EXPECT_NEAR(model.calcEnergy(s).elastic, 0.5 * k * (th - th_c) * (th - th_c), 1e-12);
}

}  // namespace
}  // namespace neckval
