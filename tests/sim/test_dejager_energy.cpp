// The assembled de Jager 10-body model (seed 002) on the NBDL frontal case:
// (1) one joint's load for a prescribed deformation against a hand
// computation, through the Simbody mobilizer (so the Bushing's coordinate
// order and frames are what builder_spatial.h says); (2) the energy balance
//   kinetic + gravity + elastic (elements + muscles) + damping work
//   - work of the prescribed base motion = constant
// over the pulse, which checks mass properties, joint frames, element and
// muscle forces against their energies, and the drive's power together.
// Project headers first (glibc's si_value macro, see test_biosid_energy.cpp).
#include "io/spec_io.h"
#include "model/builder.h"
#include "model/drive.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>
#include <cstdio>

using namespace neckval;

namespace {

CaseSpec frontal() { return loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/nbdl-frontal-15g"); }

ChannelSpec channel(const std::string& q, const std::string& joint, const std::string& comp) {
    ChannelSpec c;
    c.name = q + "." + comp;
    c.quantity = q;
    c.joint = joint;
    c.component = comp;
    return c;
}

}  // namespace

// C0-C1 (A = 3.11, Table 2) deformed by t_x = +1 mm, t_z = -0.5 mm,
// phi_y = +0.05 rad, at rest otherwise. By hand (seed 002 K):
//   f_x = 3.11 (140e3 * 1e-3 - 8e3 * 5e-4 - 800 * 0.05) = 3.11 * 96    = 298.56 N
//   f_z = 3.11 (8e3 * 1e-3 - 1083e3 * 5e-4 - 380 * 0.05) = 3.11 * -552.5 = -1718.275 N
//   m_y = 3.11 (-800 * 1e-3 + 380 * 5e-4 + 151.8 * 0.05) = 3.11 * 6.98  = 21.7078 N m
// and the head's pose relative to C1 is the rest pose (s = (0.13, 0, 1.32)
// cm, 17.5 deg) moved by R_y(17.5 deg) (t_x, 0, t_z) and turned by 0.05 rad
// more about y.
TEST(DejagerModel, C0C1LoadForPrescribedDeformationByHand) {
    const CaseSpec cs = frontal();
    SimbodyModel model(cs.modelFor("baseline"), loadDrive(cs));
    const SimTK::MultibodySystem& sys = model.getSystem();
    SimTK::State s = model.makeInitialState();
    const auto& matter = sys.getMatterSubsystem();
    const SimTK::MobilizedBody& head = matter.getMobilizedBody(SimTK::MobilizedBodyIndex(10));
    const SimTK::MobilizedBody& c1 = matter.getMobilizedBody(SimTK::MobilizedBodyIndex(9));
    // Bushing q = (phi_y, phi_z, phi_x, t_y, t_z, t_x).
    head.setOneQ(s, 0, 0.05);
    head.setOneQ(s, 4, -5e-4);
    head.setOneQ(s, 5, 1e-3);
    sys.realize(s, SimTK::Stage::Velocity);
    EXPECT_NEAR(model.calcChannel(s, channel("element6_force", "C0C1", "x")), 298.56, 1e-6);
    EXPECT_NEAR(model.calcChannel(s, channel("element6_force", "C0C1", "z")), -1718.275, 1e-6);
    EXPECT_NEAR(model.calcChannel(s, channel("element6_moment", "C0C1", "y")), 21.7078, 1e-8);
    EXPECT_NEAR(model.calcChannel(s, channel("element6_force", "C0C1", "y")), 0.0, 1e-9);
    // Geometry: what the deformation means, independently of the element.
    const double th = 17.5 * M_PI / 180;
    const SimTK::Transform X = ~c1.getBodyTransform(s) * head.getBodyTransform(s);
    const SimTK::Vec3 expect(0.0013 + std::cos(th) * 1e-3 + std::sin(th) * -5e-4, 0,
                             0.0132 - std::sin(th) * 1e-3 + std::cos(th) * -5e-4);
    EXPECT_NEAR((X.p() - expect).norm(), 0.0, 1e-12);
    const SimTK::Rotation Rexp(th + 0.05, SimTK::YAxis);
    EXPECT_NEAR((X.R().asMat33() - Rexp.asMat33()).norm(), 0.0, 1e-12);
}

// Energy balance over 0-150 ms (the whole pulse and the head's swing).
// RK-Merson at accuracy 1e-8, a step ending every 20 us, powers integrated
// by the trapezoid rule; the drive is piecewise linear in acceleration at
// 0.5 ms, so its kinks fall on grid points. Scale: the head-neck's kinetic
// plus elastic energy peaks near 1e2 J; the base (10 kg at 17.5 m/s, about
// 1.5e3 J) is removed exactly by the motion work. Tolerance 1e-3 J: a wrong
// sign or frame in any element (loads of 1e2-1e3 N over mm, 10-30 N m over
// 0.1-0.5 rad) or a muscle energy off by its own work gives 0.1-10 J.
// Measured: 6.2e-5 J (largest at 89 ms, the pulse peak); peak elastic
// 86 J, damping work 15 J, motion work 1654 J.
// With the active muscles the balance counts their work too:
//   kinetic + gravity + elastic + damping work - motion work - muscle work = const,
// muscle work = integral of -F_active dL/dt (model/muscle_hill.h).
struct Balance {
    double drift = 0, t_drift = 0, max_elastic = 0, w_diss = 0, w_motion = 0, w_muscle = 0;
    double max_watched = 0;      // largest |value| of the watched channel, if any
    double max_excitation = -1;  // largest muscle excitation (with excitations = true)
};

Balance runBalance(const ModelSpec& spec, const CaseSpec& cs, const ChannelSpec* watch = nullptr, double tEnd = 0.15,
                   bool excitations = false) {
    SimbodyModel model(spec, loadDrive(cs));
    const SimTK::MultibodySystem& sys = model.getSystem();
    SimTK::State s0 = model.makeInitialState();
    sys.realize(s0, SimTK::Stage::Acceleration);
    SimTK::RungeKuttaMersonIntegrator integ(sys);
    integ.setAccuracy(1e-8);
    integ.setConstraintTolerance(1e-8);
    integ.setAllowInterpolation(false);
    integ.initialize(s0);
    const double dt = 2e-5;
    const int n = static_cast<int>(std::lround(tEnd / dt));
    EnergyBreakdown prev = model.calcEnergy(integ.getState());
    const double e0 = prev.kinetic + prev.gravity + prev.elastic;
    Balance b;
    for (int k = 1; k <= n; ++k) {
        for (int tries = 0; integ.getTime() < k * dt - 1e-14 && tries < 10; ++tries) integ.stepTo(k * dt);
        const SimTK::State& s = integ.getState();
        sys.realize(s, SimTK::Stage::Acceleration);
        const EnergyBreakdown e = model.calcEnergy(s);
        b.w_motion += 0.5 * dt * (prev.motion_power + e.motion_power);
        b.w_diss += 0.5 * dt * (prev.dissipation_power + e.dissipation_power);
        b.w_muscle += 0.5 * dt * (prev.muscle_power + e.muscle_power);
        const double total = e.kinetic + e.gravity + e.elastic + b.w_diss - b.w_motion - b.w_muscle;
        if (std::abs(total - e0) > b.drift) {
            b.drift = std::abs(total - e0);
            b.t_drift = s.getTime();
        }
        b.max_elastic = std::max(b.max_elastic, e.elastic);
        if (watch) b.max_watched = std::max(b.max_watched, std::abs(model.calcChannel(s, *watch)));
        if (excitations)
            for (const auto& m : spec.muscles) b.max_excitation = std::max(b.max_excitation, model.calcMuscleExcitation(s, m.name));
        prev = e;
    }
    std::printf(
        "dejager: energy drift %.3e J at %.1f ms; peak elastic %.2f J; damping work %.2f J; "
        "motion work %.1f J; muscle work %.3f J\n",
        b.drift, b.t_drift * 1e3, b.max_elastic, b.w_diss,
        b.w_motion, b.w_muscle);
    return b;
}

TEST(DejagerModel, EnergyBalanceFrontal) {
    const CaseSpec cs = frontal();
    const Balance b = runBalance(cs.modelFor("baseline"), cs);
    EXPECT_LT(b.drift, 1e-3);
    EXPECT_GT(b.max_elastic, 1.0);  // the joints and muscles do work (not vacuous)
    EXPECT_GT(b.w_diss, 0.1);
    EXPECT_EQ(b.w_muscle, 0.0);  // passive muscles only
}

// Active muscles braced at 0.2, a full reflex 62 ms after the 51.5 ms onset
// (the model file's timing), from the gravity equilibrium. Same 1e-3 J: the
// contractile elements take 21 J out (measured: drift 5.8e-5 J at 88.5 ms,
// muscle work -21.1 J, lengthening against the pulse), so a force-velocity
// or line-direction error in their power is seen.
TEST(DejagerModel, EnergyBalanceFrontalWithActiveMuscles) {
    const CaseSpec cs = frontal();
    ModelSpec spec = cs.modelFor("baseline");
    spec.setParam("muscle.active.enabled", 1, {"assumed", "test"});
    spec.setParam("muscle.active.bracing", 0.2, {"assumed", "test"});
    spec.setParam("initial_state.equilibrium", 1, {"assumed", "test"});
    const Balance b = runBalance(spec, cs);
    EXPECT_LT(b.drift, 1e-3);
    EXPECT_GT(std::abs(b.w_muscle), 0.1);  // the muscles do work: the balance counts it (not vacuous)
}

// A rotation law on a bushing6's lateral angle (coordinate rotation_x, phi_x
// = Bushing q2): neutral_zone laws at all eight levels of the Kang side
// case (a lateral pulse, so the neck bends about x), zone +/- 3 deg, k_end
// 2e4 A_j N m/rad^2, undamped. The law's torque must be the generalized
// force conjugate to q2 and its energy the integral of that torque, else
// the balance drifts by the law's work. Same 1e-3 J as above (measured
// 2026-12-24: drift 1.4e-5 J, peak elastic 24.6 J, the C0-C1 law's torque
// up to 9.2 N m).
TEST(DejagerModel, EnergyBalanceLateralWithNeutralZoneLawsOnPhiX) {
    const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/kang2018-side");
    ModelSpec spec = cs.modelFor(cs.default_variant);
    for (const auto& j : spec.elements6) {
        spec.laws.push_back({j, "neutral_zone", "rotation_x"});
        const double A = spec.params.at(j + ".A").scalar();
        for (const auto& [k, v] : {std::pair<const char*, double>{".nz_k", 0.0}, {".nz_width", 3 * M_PI / 180}, {".nz_k_end", 2e4 * A}, {".nz_c", 0.0}}) {
            Param p;
            p.value = {v};
            p.origin = {"assumed", "test"};
            spec.params[j + k] = p;
        }
    }
    ChannelSpec law = channel("joint_moment", "C0C1", "");
    law.component = "";
    const Balance b = runBalance(spec, cs, &law);
    std::printf("largest C0-C1 law torque %.2f N m\n", b.max_watched);
    EXPECT_LT(b.drift, 1e-3);
    EXPECT_GT(b.max_watched, 1.0);  // N m: the C0-C1 law is engaged (not vacuous)
}

// A spine-only cut (cut = above_body_spine) against an independent path:
// above T1 the only spine link is the C7-T1 element, so Newton-Euler on C7
// and everything above it, less the pull of the muscles from T2 that cross
// the cut, must be that element's force (model/builder_spatial.h, from its
// own deformation and rate). Compared as magnitudes (the two are in
// different axes) on the Kang side test's passive model at 40 ms, mid-pulse.
// Tolerance 1e-6 N on a force of order 100 N: both are exact at one state,
// they differ by rounding. The default cut differs by the muscles' pull,
// which must be more than 0.1 N here (else the check is vacuous).
TEST(DejagerModel, SpineCutCarriesTheC7T1ElementForce) {
    const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/kang2018-side");
    SimbodyModel model(cs.modelFor(cs.default_variant), loadDrive(cs));
    const SimTK::MultibodySystem& sys = model.getSystem();
    SimTK::State s0 = model.makeInitialState();
    sys.realize(s0, SimTK::Stage::Acceleration);
    ChannelSpec cell = channel("section_force", "", "x");
    cell.body = "T1";
    cell.measure = "total";
    // Zeroed at rest, the spine-only cell reads nothing in the initial pose.
    for (const char* c : {"x", "y", "z"}) {
        ChannelSpec z = cell;
        z.component = c;
        z.measure = "zeroed";
        z.cut = "above_body_spine";
        EXPECT_NEAR(model.calcChannel(s0, z), 0.0, 1e-9) << c;
    }
    SimTK::RungeKuttaMersonIntegrator integ(sys);
    integ.setAccuracy(1e-8);
    integ.initialize(s0);
    integ.setFinalTime(0.04);
    while (integ.getTime() < 0.04 - 1e-12) integ.stepTo(0.04);
    const SimTK::State& s = integ.getState();
    sys.realize(s, SimTK::Stage::Acceleration);
    SimTK::Vec3 spine, all, element;
    for (int k = 0; k < 3; ++k) {
        const std::string c(1, "xyz"[k]);
        cell.component = c;
        cell.cut = "above_body_spine";
        spine[k] = model.calcChannel(s, cell);
        cell.cut = "above_body";
        all[k] = model.calcChannel(s, cell);
        element[k] = model.calcChannel(s, channel("element6_force", "C7T1", c));
    }
    std::printf("at 40 ms: spine cut |F| %.6f N, C7-T1 element |F| %.6f N, muscles' pull %.3f N\n", spine.norm(),
                element.norm(), (all - spine).norm());
    EXPECT_GT(element.norm(), 10.0);  // N: mid-pulse, the element is loaded
    EXPECT_NEAR(spine.norm(), element.norm(), 1e-6);
    EXPECT_GT((all - spine).norm(), 0.1);
}

// The twist set-up (cases/kang2018-twist): the base turned about the tilted
// neck line by the prescribed pin, the head welded to the lab by the halo
// constraint. The hold does no work (the head does not move), so the same
// balance must close with the pin's prescribed work in it. Same 1e-3 J.
TEST(DejagerModel, EnergyBalanceTwistWithTheHeadHeld) {
    const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/kang2018-twist");
    const Balance b = runBalance(cs.modelFor(cs.default_variant), cs);
    EXPECT_LT(b.drift, 1e-3);
    EXPECT_GT(b.max_elastic, 1.0);  // J: the twist strains the neck (not vacuous)
    EXPECT_GT(b.w_motion, 1.0);     // J: the turntable does work on it
}

// The chin-chest stop (law rotational_stop between the head and T1, variant
// calibrated: params/nbdl-frontal-t1stop.toml, active muscles, gravity
// equilibrium, the base driven by the measured T1 x, z and rotation) closes
// at 158 ms: 0-190 ms so that the balance sees it loaded (44.9 N m at 178.5
// ms). The stop's torque is the generalized force of the head's rotation
// relative to T1 (model/builder.cpp) and its elastic energy and
// Hunt-Crossley dissipation are in calcEnergy, else the balance drifts by
// the contact's work (~45 N m over ~0.08 rad: ~2 J, far above the
// 1e-3 J tolerance). The motion work counts the base's prescribed rotation
// and z slide too: the neck's moment on the turning T1 (up to ~90 N m over
// 0.37 rad) would leave tens of J unbalanced if it did not.
// Measured 2026-12-25: drift 6.3e-5 J at 88.5 ms.
TEST(DejagerModel, EnergyBalanceFrontalWithTheChinChestStop) {
    const CaseSpec cs = frontal();
    ChannelSpec stop = channel("contact_moment", "chin_chest", "");
    stop.component = "";
    const Balance b = runBalance(cs.modelFor("calibrated"), cs, &stop, 0.19);
    std::printf("largest chin-chest torque %.2f N m\n", b.max_watched);
    EXPECT_LT(b.drift, 1e-3);
    EXPECT_GT(b.max_watched, 5.0);  // N m: the stop is engaged (not vacuous)
}

// The stretch reflex on (model/muscle_hill.h): variant calibrated_stop
// (a reflex step of 0.69: calibrated's 0.905 would leave the excitation
// test below vacuous) with a
// length-feedback gain of 5 (25 ms latency, 4 stages), 0-190 ms. The reflex
// changes only the activations (z-states), and the contractile power counts
// the activation whatever drives it, so the same balance must close to the
// same 1e-3 J. Not vacuous: the reflex must lift some muscle's excitation
// above the open-loop 0.69 (the set's reflex step) by more than 0.1, so the
// muscles' work differs from the open-loop run's. Measured 2026-12-25:
// drift 6.1e-5 J at 88.5 ms, muscle work -18.6 J (-23.8 J without the
// reflex, the test above), the largest excitation 1.0 (clipped). What it
// checks is the work counting with the 120 delay states beside the 30
// activations, not the reflex law (any excitation keeps the balance;
// tests/model/test_stretch_reflex checks the law): the contractile power
// scaled by 0.98 with the reflex on drifts 0.43 J and fails.
TEST(DejagerModel, EnergyBalanceFrontalWithTheStretchReflex) {
    const CaseSpec cs = frontal();
    ModelSpec spec = cs.modelFor("calibrated_stop");
    spec.setParam("muscle.active.stretch_gain", 5, {"assumed", "test"});
    const Balance b = runBalance(spec, cs, nullptr, 0.19, true);
    std::printf("largest muscle excitation %.3f\n", b.max_excitation);
    EXPECT_LT(b.drift, 1e-3);
    EXPECT_GT(b.max_excitation, 0.79);
    EXPECT_GT(std::abs(b.w_muscle), 0.1);
}

// The vestibular drive on (model/muscle_hill.h): variant calibrated_stop
// (reflex step 0.69, as the stretch reflex's test) with a
// drive of 0.05 per g of the head's sensed acceleration (13 ms, 4 stages)
// on top of its reflex step, 0-190 ms. Like the stretch reflex it changes
// only the activations (with 6 chain states beside the 30 activations), so
// the balance must close to the same 1e-3 J. Not vacuous: the drive must
// lift the excitation above the open-loop 0.69 by more than 0.1 (the head
// reaches about 27 g). What it checks is the work counting, not the drive's
// law (tests/model/test_vestibular_drive checks the law).
TEST(DejagerModel, EnergyBalanceFrontalWithTheVestibularDrive) {
    const CaseSpec cs = frontal();
    ModelSpec spec = cs.modelFor("calibrated_stop");
    spec.setParam("muscle.active.vestibular_gain", 0.05 / 9.80665, {"assumed", "test"});
    const Balance b = runBalance(spec, cs, nullptr, 0.19, true);
    std::printf("largest muscle excitation %.3f, drift %.3g J, muscle work %.3g J\n", b.max_excitation, b.drift,
                b.w_muscle);
    EXPECT_LT(b.drift, 1e-3);
    EXPECT_GT(b.max_excitation, 0.79);
    EXPECT_GT(std::abs(b.w_muscle), 0.1);
}
