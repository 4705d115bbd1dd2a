// linear_torsion_spring, in a model written inline: a rigid bob on a pin,
// no gravity, released from 0.1 rad. The pin's moment of inertia is
// I = Izz + m d^2 = 0.01 + 2 * 0.5^2 = 0.51 kg m^2 and k = 51 N m/rad, so
// undamped th(t) = 0.1 cos(w t), w = sqrt(k / I) = 10 rad/s; with damping c,
// th(t) = 0.1 exp(-s t) (cos(wd t) + s/wd sin(wd t)), s = c / (2 I),
// wd = sqrt(w^2 - s^2). The closed forms are not the builder's path.
// neutral_zone on the same bob: inside its neutral zone it is the linear
// spring (the same period); released beyond it, energy conservation gives
// the bob's speed through th = 0 in closed form, omega = sqrt(2 U(th0) / I).
// quadratic_rotational_damping alone on the bob's pin, spun at om0:
// I om' = -c2 om|om| gives om(t) = om0 / (1 + c2 om0 t / I).
// Project headers first: glibc <signal.h> defines the macro si_value.
#include "io/spec_io.h"
#include "model/builder.h"
#include "model/drive.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace neckval {
namespace {

// One pin body, every value "assumed" (a test model).
std::string pinBody(const std::string& name, const std::string& parent, const std::string& joint, double mass,
                    double com_x, double izz, double q0) {
    auto q = [](const std::string& v, const char* unit) {
        return "{ value = " + v + ", unit = \"" + unit + "\", kind = \"assumed\", source = \"test\" }\n";
    };
    const std::string zero3 = "[0, 0, 0]";
    return "[[body]]\nname = \"" + name + "\"\nparent = \"" + parent + "\"\njoint = \"pin\"\njoint_name = \"" + joint +
           "\"\nmass = " + q(std::to_string(mass), "kg") + "com = " + q("[" + std::to_string(com_x) + ", 0, 0]", "m") +
           "inertia = " + q(std::to_string(izz), "kg m^2") + "p_parent = " + q(zero3, "m") + "p_child = " + q(zero3, "m") +
           "q0 = " + q(std::to_string(q0), "rad");
}

// The bob released from 0.1 rad on the joint law given as a [[law]] block.
std::string bobModelWith(const std::string& law) {
    return R"([model]
id = "torsion-bob"
title = "a bob on a torsion spring"
frame = "planar, rotation about z"
gravity = { value = [0, 0, 0], unit = "m/s^2", kind = "assumed", source = "none: the spring alone" }
)" + pinBody("base", "ground", "B", 1, 0, 1, 0) +
           pinBody("bob", "base", "J", 2, 0.5, 0.01, 0.1) + "\n[[law]]\njoint = \"J\"\n" + law;
}

std::string bobModel(double c) {
    return bobModelWith(R"(type = "linear_torsion_spring"
torsion_k = { value = 51, unit = "N m/rad", kind = "assumed", source = "test" }
torsion_c = { value = )" +
                        std::to_string(c) + R"(, unit = "N m s/rad", kind = "assumed", source = "test" }
)");
}

// Channel `ch` of the bob model `toml` at each of `times`, integrated at
// accuracy 1e-10 (default: the bob's pin angle).
std::vector<double> swingModel(const std::string& toml, const std::vector<double>& times, ChannelSpec ch = {}) {
    const std::string path = (std::filesystem::temp_directory_path() / "neckval_torsion_bob.toml").string();
    std::ofstream(path) << toml;
    const ModelSpec spec = loadModel(path);
    std::filesystem::remove(path);
    const BaseDrive still({0.0, 2.0}, {0.0, 0.0}, 1.0, 0.0, 1.0, 0.0);  // the base does not move
    SimbodyModel model(spec, still);
    SimTK::RungeKuttaMersonIntegrator integ(model.getSystem());
    integ.setAccuracy(1e-10);
    integ.initialize(model.makeInitialState());
    if (ch.quantity.empty()) {
        ch.name = "bob_angle";
        ch.quantity = "joint_angle";
        ch.joint = "J";
    }
    std::vector<double> out;
    for (double t : times) {
        // stepTo may return early (the first call returns at t = 0).
        for (int tries = 0; integ.getTime() < t - 1e-14 && tries < 10; ++tries) integ.stepTo(t);
        EXPECT_NEAR(integ.getTime(), t, 1e-14);
        out.push_back(model.calcChannel(integ.getState(), ch));
    }
    return out;
}

std::vector<double> swing(double c, const std::vector<double>& times) { return swingModel(bobModel(c), times); }

std::string neutralZone(double k, double w, double k_end) {
    auto q = [](double v, const char* unit) {
        return "{ value = " + std::to_string(v) + ", unit = \"" + unit + "\", kind = \"assumed\", source = \"test\" }\n";
    };
    return "type = \"neutral_zone\"\nnz_k = " + q(k, "N m/rad") + "nz_width = " + q(w, "rad") +
           "nz_k_end = " + q(k_end, "N m/rad^2");
}

const double kI = 0.51, kK = 51.0, kW = std::sqrt(kK / kI);

TEST(TorsionSpring, UndampedPeriodIsTwoPiSqrtIOverK) {
    const double T = 2 * M_PI / kW;
    const auto th = swing(0.0, {T / 4, T / 2, T});
    // 1e-6 rad: the integrator at 1e-10 keeps the phase error far below;
    // a wrong inertia or stiffness by 1 % shifts th(T/2) by ~3e-3 rad.
    EXPECT_NEAR(th[0], 0.0, 1e-6);
    EXPECT_NEAR(th[1], -0.1, 1e-6);
    EXPECT_NEAR(th[2], 0.1, 1e-6);
}

TEST(TorsionSpring, DampingDecaysAsTheClosedForm) {
    const double c = 2.04, s = c / (2 * kI), wd = std::sqrt(kW * kW - s * s);  // s = 2 /s, 20 % of w
    for (double t : {0.1, 0.3, 0.5}) {
        const double want = 0.1 * std::exp(-s * t) * (std::cos(wd * t) + s / wd * std::sin(wd * t));
        // Same 1e-6 rad; a damping of the wrong sign grows instead of decaying.
        EXPECT_NEAR(swing(c, {t})[0], want, 1e-6) << "t = " << t;
    }
}

TEST(NeutralZone, InsideTheZoneItIsTheLinearSpring) {
    // Zone half width 0.2 rad > the 0.1 rad swing: k_end never acts.
    const double T = 2 * M_PI / kW;
    const auto th = swingModel(bobModelWith(neutralZone(kK, 0.2, 5000)), {T / 2, T});
    EXPECT_NEAR(th[0], -0.1, 1e-6);  // the same 1e-6 rad as the torsion spring
    EXPECT_NEAR(th[1], 0.1, 1e-6);
}

TEST(NeutralZone, BeyondTheZoneEnergyGivesTheSpeedThroughZero) {
    // w = 0.05 rad, k_end = 2000 N m/rad^2, released from 0.1 rad:
    // U = 1/2 k 0.1^2 + k_end (0.1 - 0.05)^3 / 3 = 0.255 + 0.0833 = 0.3383 J,
    // omega(th = 0) = sqrt(2 U / I) = 1.1518 rad/s (the linear spring alone: 1.0).
    const double U = 0.5 * kK * 0.01 + 2000.0 * 0.05 * 0.05 * 0.05 / 3.0, want = std::sqrt(2 * U / kI);
    ChannelSpec w;
    w.name = "bob_speed";
    w.quantity = "angular_velocity";
    w.body = "bob";
    w.relative_to = "base";
    std::vector<double> times;
    for (int k = 1; k <= 400; ++k) times.push_back(k * 5e-4);  // 0.2 s: the first pass through 0 (T/4 < 0.16 s)
    double peak = 0;
    for (double v : swingModel(bobModelWith(neutralZone(kK, 0.05, 2000)), times, w)) peak = std::max(peak, std::abs(v));
    // 1e-4 rad/s: sampling the flat peak every 0.5 ms misses by < 4e-6 rad/s;
    // k_end 10 % off moves omega by 0.01 rad/s, a torque of the wrong sign by far more.
    EXPECT_NEAR(peak, want, 1e-4);
}

TEST(QuadraticRotationalDamping, AFreeSpinSlowsAsTheClosedForm) {
    const double c2 = 0.2, om0 = 5.0;  // N m s^2/rad^2, rad/s
    const std::string path = (std::filesystem::temp_directory_path() / "neckval_quadratic_bob.toml").string();
    std::ofstream(path) << bobModelWith("type = \"quadratic_rotational_damping\"\nrot_c2 = { value = " + std::to_string(c2) +
                                        ", unit = \"N m s^2/rad^2\", kind = \"assumed\", source = \"test\" }\n");
    const ModelSpec spec = loadModel(path);
    std::filesystem::remove(path);
    const BaseDrive still({0.0, 2.0}, {0.0, 0.0}, 1.0, 0.0, 1.0, 0.0);
    SimbodyModel model(spec, still);
    SimTK::State s0 = model.makeInitialState();
    model.getSystem().getMatterSubsystem().getMobilizedBody(SimTK::MobilizedBodyIndex(2)).setOneU(s0, 0, om0);
    SimTK::RungeKuttaMersonIntegrator integ(model.getSystem());
    integ.setAccuracy(1e-10);
    integ.initialize(s0);
    ChannelSpec w;
    w.name = "bob_speed";
    w.quantity = "angular_velocity";
    w.body = "bob";
    w.relative_to = "base";
    for (double t : {0.1, 0.5, 2.0}) {
        for (int tries = 0; integ.getTime() < t - 1e-14 && tries < 10; ++tries) integ.stepTo(t);
        const double want = om0 / (1 + c2 * om0 * t / kI);
        // 1e-6 rad/s of 1-5 rad/s: the integrator at 1e-10; a linear damper
        // of the same initial torque (c = c2 om0 = 1 N m s/rad) gives 4.11
        // rad/s at 0.1 s against 4.18 and 0.19 against 1.69 at 2 s.
        EXPECT_NEAR(model.calcChannel(integ.getState(), w), want, 1e-6) << "t = " << t;
    }
}

}  // namespace
}  // namespace neckval
