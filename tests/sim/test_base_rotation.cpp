// The effect base_rotation on the NBDL frontal case: the base pitched about
// lab y through the T1 origin by a prescribed angular acceleration table,
// on top of the driven slide. Closed form for a constant table alpha0:
//   theta = alpha0 t^2 / 2, omega = alpha0 t, angular acceleration alpha0,
// and the pivot (T1 origin) moves by the slide only. Checked through the
// model's own channels at several times (prescribed motion, no integration).
// Project headers first (glibc's si_value macro, see test_biosid_energy.cpp).
#include "diagnose/effects.h"
#include "io/spec_io.h"
#include "model/builder.h"
#include "model/drive.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>

using namespace neckval;

namespace {

ChannelSpec channel(const std::string& q, const std::string& body, const std::string& comp,
                    const std::string& point = "", const std::string& rel = "") {
    ChannelSpec c;
    c.name = q + "." + body + "." + comp;
    c.quantity = q;
    c.body = body;
    c.component = comp;
    c.point = point;
    c.relative_to = rel;
    return c;
}

}  // namespace

TEST(BaseRotation, ConstantAngularAccelerationClosedForm) {
    CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/nbdl-frontal-15g");
    ASSERT_FALSE(cs.diagnosis.base_rotation_accel.empty());
    const double alpha0 = 40.0;  // rad/s^2
    cs.diagnosis.base_rotation_t = {0.0, 0.15, 0.3};
    cs.diagnosis.base_rotation_accel = {alpha0, alpha0, alpha0};
    const ModelSpec nominal = cs.modelFor("baseline");
    const EffectedModel em = applyEffect("base_rotation", {}, cs, nominal);
    const BaseDrive drive = loadDrive(cs);
    SimbodyModel model(em.model, drive);
    const SimTK::MultibodySystem& sys = model.getSystem();
    for (double t : {0.0, 0.05, 0.1, 0.2}) {
        SimTK::State s = model.makeInitialState();
        s.updTime() = t;
        sys.realize(s, SimTK::Stage::Time);
        sys.prescribe(s);
        sys.realize(s, SimTK::Stage::Acceleration);
        EXPECT_NEAR(model.calcChannel(s, channel("rotation_bryant", "T1", "y")), 0.5 * alpha0 * t * t, 1e-12) << t;
        EXPECT_NEAR(model.calcChannel(s, channel("angular_velocity_3d", "T1", "y")), alpha0 * t, 1e-12) << t;
        EXPECT_NEAR(model.calcChannel(s, channel("angular_acceleration_3d", "T1", "y")), alpha0, 1e-9) << t;
        // The whole base turns (T2 with T1 welded): the muscles' thorax ends go with it.
        EXPECT_NEAR(model.calcChannel(s, channel("rotation_bryant", "T2", "y")), 0.5 * alpha0 * t * t, 1e-12) << t;
        // The pivot, T1's origin, only slides.
        const double x = drive.calcAngle(t) - drive.calcAngle(0);
        EXPECT_NEAR(model.calcChannel(s, channel("displacement_lab", "T1", "x", "origin")), x, 1e-12) << t;
        EXPECT_NEAR(model.calcChannel(s, channel("displacement_lab", "T1", "z", "origin")), 0.0, 1e-12) << t;
        // T2's origin, 2.28 cm below the pivot, swings on that radius.
        const double th = 0.5 * alpha0 * t * t, r = 0.0228;
        EXPECT_NEAR(model.calcChannel(s, channel("displacement_lab", "T2", "x", "origin")), x - r * std::sin(th), 1e-12) << t;
        EXPECT_NEAR(model.calcChannel(s, channel("displacement_lab", "T2", "z", "origin")), r * (1 - std::cos(th)), 1e-12) << t;
    }
}

// Without the effect the model is the seed's: the base does not turn.
TEST(BaseRotation, NominalBaseDoesNotTurn) {
    const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/nbdl-frontal-15g");
    SimbodyModel model(cs.modelFor("baseline"), loadDrive(cs));
    SimTK::State s = model.makeInitialState();
    s.updTime() = 0.1;
    model.getSystem().realize(s, SimTK::Stage::Time);
    model.getSystem().prescribe(s);
    model.getSystem().realize(s, SimTK::Stage::Position);
    EXPECT_EQ(model.calcChannel(s, channel("rotation_bryant", "T1", "y")), 0.0);
}
