// The neck-load quantities (model/section_loads.h) against closed forms, on
// a model written inline: a sled (driven slider along x), a "neck" welded
// to it and a "head" on a pin (or welded), gravity -9.81 m/s^2 along y.
//  - static, all welded: the section above the sled carries the total
//    weight, F = (m_n + m_h) g up, and its moment about the neck origin is
//    the weights times their lever arms, M_z = sum m_i g x_i;
//  - the sled accelerating at A along x: F = sum m_i (A x - g), M_z =
//    sum m_i (g x_i - A y_i), zeroed F = (m_n + m_h) A x;
//  - the head released from horizontal on a free pin: I = Izz + m d^2,
//    alpha = m g d / I, so the pin carries F_y = m g (1 - m d^2 / I) and no
//    moment (Newton's second law on the head, m (a_cm - g)).
// Simbody's calcMobilizerReactionForces is checked against the same closed
// forms: the weld's and the pin's reaction is the force and moment on the
// child at its M frame origin, ground axes.
// Project headers first: glibc <signal.h> defines the macro si_value.
#include "common/make_channel.h"
#include "io/spec_io.h"
#include "model/builder.h"
#include "model/drive.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace neckval {
namespace {

const double kG = 9.81, kMn = 1.5, kMh = 4.0;

std::string q(const std::string& v, const char* unit) {
    return "{ value = " + v + ", unit = \"" + unit + "\", kind = \"assumed\", source = \"test\" }\n";
}

std::string model(bool head_pin) {
    return R"([model]
id = "load-test"
title = "sled, welded neck, head on a pin"
frame = "x along the sled, y up (gravity -y), pins about z"
gravity = )" +
           q("[0, -9.81, 0]", "m/s^2") +
           "[[body]]\nname = \"sled\"\nparent = \"ground\"\njoint = \"slider\"\njoint_name = \"S\"\naxis = " +
           q("[1, 0, 0]", "1") + "mass = " + q("10", "kg") + "com = " + q("[0, 0, 0]", "m") +
           "inertia = " + q("[1, 1, 1]", "kg m^2") + "p_parent = " + q("[0, 0, 0]", "m") +
           "p_child = " + q("[0, 0, 0]", "m") +
           "[[body]]\nname = \"neck\"\nparent = \"sled\"\njoint = \"weld\"\njoint_name = \"W\"\nmass = " + q("1.5", "kg") +
           "com = " + q("[0.02, 0.05, 0]", "m") + "inertia = " + q("[0.01, 0.01, 0.01]", "kg m^2") +
           "p_parent = " + q("[0, 0.1, 0]", "m") + "p_child = " + q("[0, 0, 0]", "m") +
           "[[body]]\nname = \"head\"\nparent = \"neck\"\njoint = \"" + (head_pin ? "pin" : "weld") +
           "\"\njoint_name = \"H\"\nmass = " + q("4", "kg") + "com = " + q("[0.2, 0, 0]", "m") +
           "inertia = " + q("[0.02, 0.02, 0.02]", "kg m^2") + "p_parent = " + q("[0, 0.15, 0]", "m") +
           "p_child = " + q("[0, 0, 0]", "m") + (head_pin ? "q0 = " + q("0", "rad") : std::string());
}

using testing::makeChannel;

struct Loads {
    std::unique_ptr<SimbodyModel> m;
    SimTK::State s;
    double get(const std::string& quantity, const std::string& body, const std::string& joint, const std::string& c,
               const std::string& measure = "total", const std::string& cut = "below_body") const {
        return m->calcChannel(s, makeChannel(quantity, body, joint, c, measure, cut));
    }
};

Loads makeLoads(bool head_pin, double sled_accel) {
    const std::string path = (std::filesystem::temp_directory_path() / "neckval_load_test.toml").string();
    std::ofstream(path) << model(head_pin);
    const ModelSpec spec = loadModel(path);
    std::filesystem::remove(path);
    Loads l;
    l.m = std::make_unique<SimbodyModel>(
        spec, BaseDrive::translational({0.0, 2.0}, {sled_accel, sled_accel}, 0.0, 1.0, 0.0, 0.0));
    l.s = l.m->makeInitialState();
    l.m->getSystem().realize(l.s, SimTK::Stage::Acceleration);
    return l;
}

// Tolerance: 1e-9 N (N m) on loads of order 10-50: the closed forms and the
// inverse dynamics differ by rounding only.
const double kTol = 1e-9;

TEST(SectionLoads, StaticHangingSectionCarriesTheWeightTimesItsLeverArm) {
    const Loads l = makeLoads(false, 0.0);
    EXPECT_NEAR(l.get("section_force", "neck", "", "y"), (kMn + kMh) * kG, kTol);
    EXPECT_NEAR(l.get("section_force", "neck", "", "x"), 0.0, kTol);
    // Levers about the neck origin: neck com x 0.02, head com x 0.2.
    EXPECT_NEAR(l.get("section_moment", "neck", "", "z"), kMn * kG * 0.02 + kMh * kG * 0.2, kTol);
    EXPECT_NEAR(l.get("section_force", "neck", "", "y", "zeroed"), 0.0, kTol);
    EXPECT_NEAR(l.get("section_moment", "neck", "", "z", "zeroed"), 0.0, kTol);
    // The head alone: its weight about its origin (lever 0.2 m).
    EXPECT_NEAR(l.get("section_moment", "head", "", "z"), kMh * kG * 0.2, kTol);
    // Simbody's weld reaction: on the child (neck), at its M origin (the neck origin), ground axes.
    EXPECT_NEAR(l.get("mobilizer_reaction_force", "", "W", "y"), (kMn + kMh) * kG, kTol);
    EXPECT_NEAR(l.get("mobilizer_reaction_moment", "", "W", "z"), kMn * kG * 0.02 + kMh * kG * 0.2, kTol);
}

TEST(SectionLoads, AcceleratedSledSectionIsMassTimesAccelerationMinusGravity) {
    const double A = 5.0;
    const Loads l = makeLoads(false, A);
    EXPECT_NEAR(l.get("section_force", "neck", "", "x"), (kMn + kMh) * A, kTol);
    EXPECT_NEAR(l.get("section_force", "neck", "", "y"), (kMn + kMh) * kG, kTol);
    // M_z = sum m (g x - A y), (x, y) of each com from the neck origin.
    const double mz = kMn * (kG * 0.02 - A * 0.05) + kMh * (kG * 0.2 - A * 0.15);
    EXPECT_NEAR(l.get("section_moment", "neck", "", "z"), mz, kTol);
    EXPECT_NEAR(l.get("section_force", "neck", "", "x", "zeroed"), (kMn + kMh) * A, kTol);
    EXPECT_NEAR(l.get("section_force", "neck", "", "y", "zeroed"), 0.0, kTol);
    EXPECT_NEAR(l.get("mobilizer_reaction_force", "", "W", "x"), (kMn + kMh) * A, kTol);
    EXPECT_NEAR(l.get("mobilizer_reaction_moment", "", "W", "z"), mz, kTol);
}

// cut = above_body: the neck (welded to the sled, as Kang's potted T1) is
// left out, so the cell reads the head alone, moments still about the neck
// origin: F_x = m_h A, M_z = m_h (g x_h - A y_h) with the head com at
// (0.2, 0.15) from it; zeroed, the head's weight drops out.
TEST(SectionLoads, CutAboveBodyLeavesTheHeldBodysInertiaOut) {
    const double A = 5.0;
    const Loads l = makeLoads(false, A);
    EXPECT_NEAR(l.get("section_force", "neck", "", "x", "total", "above_body"), kMh * A, kTol);
    EXPECT_NEAR(l.get("section_force", "neck", "", "y", "total", "above_body"), kMh * kG, kTol);
    EXPECT_NEAR(l.get("section_moment", "neck", "", "z", "total", "above_body"), kMh * (kG * 0.2 - A * 0.15), kTol);
    EXPECT_NEAR(l.get("section_force", "neck", "", "x", "zeroed", "above_body"), kMh * A, kTol);
    EXPECT_NEAR(l.get("section_force", "neck", "", "y", "zeroed", "above_body"), 0.0, kTol);
    EXPECT_NEAR(l.get("section_moment", "neck", "", "z", "zeroed", "above_body"), -kMh * A * 0.15, kTol);
    // The difference from the default cut is the neck's own inertia, m_n (A - g).
    EXPECT_NEAR(l.get("section_force", "neck", "", "x") - l.get("section_force", "neck", "", "x", "total", "above_body"),
                kMn * A, kTol);
}

TEST(SectionLoads, HeadReleasedOnAFreePinIsNewtonsSecondLaw) {
    const Loads l = makeLoads(true, 0.0);
    const double d = 0.2, I = 0.02 + kMh * d * d;
    const double fy = kMh * kG * (1 - kMh * d * d / I);  // m (a_cm - g), a_cm = alpha d down
    EXPECT_NEAR(l.get("section_force", "head", "", "y"), fy, kTol);
    EXPECT_NEAR(l.get("section_force", "head", "", "x"), 0.0, kTol);
    EXPECT_NEAR(l.get("section_moment", "head", "", "z"), 0.0, kTol);  // a free pin carries no moment about z
    EXPECT_NEAR(l.get("mobilizer_reaction_force", "", "H", "y"), fy, kTol);
    EXPECT_NEAR(l.get("mobilizer_reaction_moment", "", "H", "z"), 0.0, kTol);
    // The whole section above the sled: the neck's weight plus the head's pin load.
    EXPECT_NEAR(l.get("section_force", "neck", "", "y"), kMn * kG + fy, kTol);
}

// The builder calls each quantity's function from the channel-quantity
// table: channels prepared once (their specs gone when read, as a run's are
// copied) read exactly what calcChannel computes on the spot (the same
// function on the same state, so equal to the last bit), and a quantity the
// table lacks is refused with the message the builder has always given.
TEST(SectionLoads, PreparedChannelsReadWhatCalcChannelDoes) {
    const Loads l = makeLoads(true, 0.0);
    {
        const std::vector<ChannelSpec> chs = {makeChannel("section_force", "head", "", "y"),
                                              makeChannel("mobilizer_reaction_force", "", "H", "y"),
                                              makeChannel("section_moment", "neck", "", "z", "zeroed")};
        l.m->prepareChannels(chs);
    }
    EXPECT_EQ(l.m->calcPreparedChannel(l.s, 0), l.get("section_force", "head", "", "y"));
    EXPECT_EQ(l.m->calcPreparedChannel(l.s, 1), l.get("mobilizer_reaction_force", "", "H", "y"));
    EXPECT_EQ(l.m->calcPreparedChannel(l.s, 2), l.get("section_moment", "neck", "", "z", "zeroed"));
    try {
        l.get("section_torque", "neck", "", "z");
        ADD_FAILURE() << "an unknown quantity was computed";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "channel 'section_torque_z': unknown quantity 'section_torque'");
    }
}

}  // namespace
}  // namespace neckval
