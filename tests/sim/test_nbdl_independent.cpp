// NBDL frontal's independent truth (tests/common/truth/nbdl_truth.h: the
// de Jager 10-body model reduced to the sagittal plane, absolute body
// coordinates, forces between bodies, own RK4) checked before it is
// trusted as truth for the diagnosis (issue 15):
//  - effect-free, it reproduces neckval's Simbody 3-D simulation of
//    nbdl-frontal-15g's baseline variant on the head channels and the neck loads;
//  - it is converged (h = 10 us against 20 us);
//  - its own equations balance energy: T + V_g + U_el - E(0) equals the
//    base's input work minus the damping work (plus, for a time-varying A,
//    the explicit dU/dt);
//  - where a mechanism means the same physics as a catalog effect, the two
//    paths agree (so a wrong verdict is the diagnosis's, not a generator bug);
//  - the out-of-catalog mechanisms are visible above 30 dB noise.
// Project headers first: glibc <signal.h> (pulled in by gtest) defines a
// macro `si_value`, which spec.h and units.h use as a parameter name.
#include "io/spec_io.h"
#include "model/builder.h"
#include "model/drive.h"
#include "sim/simulate.h"
#include "truth/nbdl_truth.h"
#include "truth/trial.h"
#include "truth/util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace neckval;
using namespace neckval::truth;

namespace {

constexpr double kG = 9.80665;
constexpr double kDeg = M_PI / 180.0;

const CaseSpec& nbdl() {
    static const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/nbdl-frontal-15g");
    return cs;
}
const Mechanism kNone{"none", "none", "none", {}, ""};

int outEvery(const CaseSpec& cs, double h) { return static_cast<int>(std::lround(cs.sim.output_dt / h)); }

struct Band {
    const char* name;
    double unit;  // the printing unit (SI per unit)
    const char* label;
};

// The effect-free truth against Simbody (the case's Rosenbrock-W at accuracy
// 3e-6, within 0.02 % of an RK-Merson 1e-9 run on every channel, worst
// 0.0115 %: test_declared_accuracy). Band: 0.05 % of each channel's peak,
// 2.5 x Simbody's declared error (the truth's own, h against 2h, is below
// 1e-6 of it): the two paths share the model's numbers and differ in
// coordinates, integrator and the pulse's integration, so what is left is
// the integrators' error; a 3-D effect the planar reduction missed (a roll,
// a yaw, a lateral force), a wrong frame or a misread law would show far
// above it (measured: 0.007 % on head_accel_x, 27 g peak; 0.005 deg on
// head_rot_y, 112 deg peak; 0.09 N on the 1.3 kN upper neck tension).
TEST(NbdlIndependent, EffectFreeMatchesSimbody) {
    const CaseSpec& cs = nbdl();
    const ModelSpec m = cs.modelFor("baseline");
    const BaseDrive drive = loadDrive(cs);
    SimbodyModel model(m, drive);
    auto t0 = std::chrono::steady_clock::now();
    const Series sim = simulate(model, cs.sim, cs.channels);
    const double tSim = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const NbdlInputs in = loadNbdlInputs(cs);
    t0 = std::chrono::steady_clock::now();
    const NbdlTrace tr = solveNbdl(m, in, kNone, 1e-5, cs.sim.t_end, outEvery(cs, 1e-5));
    const double tTruth = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const NbdlTrace coarse = solveNbdl(m, in, kNone, 2e-5, cs.sim.t_end, outEvery(cs, 2e-5));
    std::printf("wall time: Simbody %.2f s, truth (h = 10 us) %.2f s\n", tSim, tTruth);
    ASSERT_EQ(sim.t.size(), tr.t.size());
    for (size_t k = 0; k < tr.t.size(); k += 100) EXPECT_NEAR(sim.t[k], tr.t[k], 1e-12);
    const std::vector<Band> bands = {
        {"head_accel_x", kG, "g"},
        {"head_accel_z", kG, "g"},
        {"head_accel_res", kG, "g"},
        {"head_angaccel_y", 1, "rad/s^2"},
        {"head_disp_x", 1e-3, "mm"},
        {"head_disp_z", 1e-3, "mm"},
        {"head_rot_y", kDeg, "deg"},
        {"neck_rot_y", kDeg, "deg"},
        {"head_lag", kDeg, "deg"},
        {"upper_neck_force_x", 1, "N"},
        {"upper_neck_force_z", 1, "N"},
        {"c0c1_moment_y", 1, "N m"},
        {"c7t1_moment_y", 1, "N m"},
    };
    for (const auto& b : bands) {
        const auto& a = tr.channel(b.name);
        const auto& s = sim.get(b.name).values;
        const double tol = 5e-4 * peakAbs(s);
        const double d = maxAbsDiff(a, s), self = maxAbsDiff(a, coarse.channel(b.name));
        std::printf("%-20s max |truth - Simbody| %9.4f %s (peak %8.3f %s, %.4f %%); h vs 2h %.1e %s\n", b.name,
                    d / b.unit, b.label, peakAbs(s) / b.unit, b.label, 100 * d / peakAbs(s), self / b.unit, b.label);
        EXPECT_LT(d, tol) << b.name;
        EXPECT_LT(self, 0.01 * tol) << b.name << ": RK4 not converged at h = 10 us";
    }
}

// The truth's own equations: E(t) - E(0) = W_in - W_d (+ W_explicit for
// A(t)) + W_m (active_muscles: the contractile elements' work on the
// bodies, -int F_a dL/dt, an input). All the integrals are RK4 states, so the balance holds to the
// integrator's error; band 1e-6 of the input work's peak (about 1.4 kJ: the
// base brings the 6.3 kg head-neck to 17-18 m/s, the sled's speed change). Measured: 5e-12 of it
// effect-free, 4e-9 with the decaying A (its kink at t0 inside a step),
// 7e-11 with active muscles (bracing 0.1, reflex 0.8 at 40 ms: 8e-8 J of
// 1107 J, the muscles' work reaching 55.8 J, which left out would leave a
// 55.8 J residual: asserted above 1e3 x the residual, so the balance checks
// the contractile work); an uncounted force or a sign error in a power
// shows at 1e-2 and more.
TEST(NbdlIndependent, EnergyBalance) {
    const CaseSpec& cs = nbdl();
    const ModelSpec m = cs.modelFor("baseline");
    const NbdlInputs in = loadNbdlInputs(cs);
    const std::vector<Mechanism> ms = {kNone,
                                       {"in_catalog", "stiffness_decay", "", {{"t0", 60}, {"ratio", 0.3}, {"tau", 10}}, ""},
                                       {"out_of_catalog", "coulomb_friction", "", {{"moment", 1.0}}, ""},
                                       {"out_of_catalog", "flexion_stop", "", {{"level", 0}, {"angle", 5}, {"k", 500}}, ""},
                                       {"out_of_catalog", "chin_contact", "", {{"angle", 80}, {"k", 100}}, ""},
                                       {"in_catalog", "base_rotation", "", {}, ""},
                                       {"in_catalog", "upper_joint_nonlinear", "", {{"factor", 0.3}, {"width", 8}, {"k_end", 300}}, ""},
                                       {"in_catalog", "shear_compliance", "", {{"factor", 0.3}}, ""},
                                       {"in_catalog", "t1_motion", "", {}, ""},
                                       {"in_catalog", "active_muscles", "", {{"bracing", 0.1}, {"reflex", 0.8}, {"delay", 40}}, ""}};
    for (const auto& mech : ms) {
        const NbdlTrace tr = solveNbdl(m, in, mech, 1e-5, cs.sim.t_end, 50);
        double worst = 0, worstNoMuscle = 0;
        const double scale = std::max(peakAbs(tr.work_in), 1.0);
        for (size_t k = 0; k < tr.t.size(); ++k) {
            const double r = tr.energy[k] - tr.energy[0] - tr.work_in[k] + tr.dissipated[k] - tr.work_explicit[k];
            worst = std::max(worst, std::abs(r - tr.work_muscle[k]));
            worstNoMuscle = std::max(worstNoMuscle, std::abs(r));
        }
        std::printf(
            "%-22s energy residual %.2e J; input work up to %.2f J, dissipated %.2f J, explicit %.3f J, muscle work "
            "up to %.3f J (without it %.2e J)\n",
            mech.id.c_str(), worst, scale, tr.dissipated.back(), tr.work_explicit.back(), peakAbs(tr.work_muscle),
            worstNoMuscle);
        EXPECT_LT(worst, 1e-6 * scale) << mech.id;
        EXPECT_GT(tr.dissipated.back(), 0.01 * scale) << mech.id << ": the elements must dissipate";
        // The balance must need the muscle work where there is some (else it checks nothing).
        if (mech.id == "active_muscles") EXPECT_GT(worstNoMuscle, 1e3 * worst) << "the contractile work is not counted";
        else EXPECT_EQ(peakAbs(tr.work_muscle), 0.0) << mech.id << ": no contractile element";
    }
}

// What a two-path comparison needs: the case's drive for Simbody, its
// default variant's model and the truth's inputs, the four compared head
// channels, and the effect-free truth to measure a mechanism's RMS change against.
struct TwoPaths {
    const CaseSpec& cs = nbdl();
    const BaseDrive drive = loadDrive(cs);
    const ModelSpec m = cs.modelFor(cs.default_variant);
    const NbdlInputs in = loadNbdlInputs(cs);
    const std::vector<std::string> compared = {"head_accel_x", "head_accel_z", "head_angaccel_y", "head_rot_y"};
    const NbdlTrace nominal = solveNbdl(m, in, kNone, 1e-5, cs.sim.t_end, outEvery(cs, 1e-5));
};

// Same physics, two paths: the catalog's effect through Simbody against
// this truth's definition at a fixed mid-range size. Bands 0.02 g on the
// head accelerations and 0.05 deg on its rotation (measured effect-free:
// 0.002 g, 0.005 deg; shear_compliance x0.3 the same, t1_motion 0.003 g,
// 0.008 deg, 2026-12-24; the time-varying A and the moving base are
// evaluated per step by both), well under the 5 % of RMS a draw must
// change; except the head accelerations with added_head_mass, where the
// truth's sensor stays at the head's own cg while the catalog's channel
// follows the recombined cg (1 kg at +20 mm moves it 3.5 mm: at ~1600
// rad/s^2 and ~30 rad/s about 0.6 g; band 1 g).
TEST(NbdlIndependent, SameFormMechanismsAgreeWithTheCatalog) {
    const TwoPaths P;
    const std::vector<Mechanism> ms = {
        {"in_catalog", "stiffness_decay", "", {{"t0", 60}, {"ratio", 0.4}, {"tau", 10}}, ""},
        {"in_catalog", "upper_joint_compliance", "", {{"factor", 0.3}}, ""},
        {"in_catalog", "added_head_mass", "", {{"mass", 1.0}, {"dx", 20}}, ""},
        {"in_catalog", "time_offset", "", {{"dt", 4}}, ""},
        {"in_catalog", "gravity_offset", "", {}, ""},
        {"in_catalog", "base_rotation", "", {}, ""},
        {"in_catalog", "upper_joint_nonlinear", "", {{"factor", 0.3}, {"width", 8}, {"k_end", 300}}, ""},
        {"in_catalog", "shear_compliance", "", {{"factor", 0.3}}, ""},
        {"in_catalog", "t1_motion", "", {}, ""},
    };
    for (const auto& mech : ms) {
        const NbdlTrace a = solveNbdl(P.m, P.in, mech, 1e-5, P.cs.sim.t_end, outEvery(P.cs, 1e-5));
        const Series b = simulateCatalogNbdl(P.cs, P.drive, mech);
        const double dAx = maxAbsDiff(a.ax, b.get("head_accel_x").values);
        const double dAz = maxAbsDiff(a.az, b.get("head_accel_z").values);
        const double dRot = maxAbsDiff(a.rot, b.get("head_rot_y").values);
        std::printf(
            "%-24s max |independent - catalog|: head_accel_x %.3f g, head_accel_z %.3f g, head_rot_y %.3f deg; "
            "RMS change %.1f %%\n",
            mech.id.c_str(), dAx / kG, dAz / kG, dRot / kDeg, 100 * calcNbdlRmsChange(a, P.nominal, P.compared, 0.2));
        const double bandA = mech.id == "added_head_mass" ? 1 * kG : 0.02 * kG;
        EXPECT_LT(dAx, bandA) << mech.id;
        EXPECT_LT(dAz, bandA) << mech.id;
        EXPECT_LT(dRot, 0.05 * kDeg) << mech.id;
    }
}

// active_muscles, two paths: the catalog's effect (model/muscle_hill
// through Simbody: the activations z states of the force subsystem under
// Rosenbrock-W's error control, a breakpoint at the reflex) against this
// truth's contractile element written from its definition (equivalent
// forms, own activation states in its RK4, the reflex step split inside
// its step). Three settings: the self-check's (bracing 0.1, reflex 0.8,
// delay 40 ms), a reflex below the bracing (0.5 -> 0.2 at 100 ms: the
// deactivation branch) and a full reflex from rest at the published 62 ms
// delay. Bands as the other same-form mechanisms (0.02 g on the head
// accelerations, 0.05 deg on its rotation and on the head lag): what is
// left is the two integrators' error (measured 2026-12-24: at most 0.0025
// g, 0.0034 deg on head_rot_y, 0.0020 deg on head_lag, 0.002 N m on the
// ~25 N m C0-C1 moment, for RMS changes of 25-47 %), far under the 5 % of
// RMS a draw must change; a wrong branch of f_V, a swapped time constant
// or a force-velocity on a wrong rate would show far above them. The truth
// is converged there too (h against 2h, under 1 % of the bands).
TEST(NbdlIndependent, ActiveMusclesAgreeWithTheCatalog) {
    const TwoPaths P;
    const std::vector<Mechanism> ms = {
        {"in_catalog", "active_muscles", "", {{"bracing", 0.1}, {"reflex", 0.8}, {"delay", 40}}, ""},
        {"in_catalog", "active_muscles", "", {{"bracing", 0.5}, {"reflex", 0.2}, {"delay", 100}}, ""},
        {"in_catalog", "active_muscles", "", {{"bracing", 0.0}, {"reflex", 1.0}, {"delay", 62}}, ""},
    };
    for (const auto& mech : ms) {
        auto t0 = std::chrono::steady_clock::now();
        const NbdlTrace a = solveNbdl(P.m, P.in, mech, 1e-5, P.cs.sim.t_end, outEvery(P.cs, 1e-5));
        const double tTruth = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const NbdlTrace coarse = solveNbdl(P.m, P.in, mech, 2e-5, P.cs.sim.t_end, outEvery(P.cs, 2e-5));
        t0 = std::chrono::steady_clock::now();
        const Series b = simulateCatalogNbdl(P.cs, P.drive, mech);
        const double tSim = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double dAx = maxAbsDiff(a.ax, b.get("head_accel_x").values);
        const double dAz = maxAbsDiff(a.az, b.get("head_accel_z").values);
        const double dRot = maxAbsDiff(a.rot, b.get("head_rot_y").values);
        const double dLag = maxAbsDiff(a.lag, b.get("head_lag").values);
        const double dMy = maxAbsDiff(a.my, b.get("c0c1_moment_y").values);
        std::printf(
            "active_muscles bracing %.2f reflex %.2f delay %.0f ms: max |independent - catalog| head_accel_x %.4f g, "
            "head_accel_z %.4f g, head_rot_y %.4f deg, head_lag %.4f deg, c0c1_moment_y %.4f N m (peak %.2f); RMS "
            "change %.1f %%; wall truth %.1f s, Simbody %.1f s\n",
            mech.param("bracing"), mech.param("reflex"), mech.param("delay"), dAx / kG, dAz / kG, dRot / kDeg,
            dLag / kDeg, dMy, peakAbs(a.my), 100 * calcNbdlRmsChange(a, P.nominal, P.compared, 0.2), tTruth, tSim);
        EXPECT_LT(dAx, 0.02 * kG) << mech.param("bracing");
        EXPECT_LT(dAz, 0.02 * kG) << mech.param("bracing");
        EXPECT_LT(dRot, 0.05 * kDeg) << mech.param("bracing");
        EXPECT_LT(dLag, 0.05 * kDeg) << mech.param("bracing");
        const double selfA = std::max(maxAbsDiff(a.ax, coarse.ax), maxAbsDiff(a.az, coarse.az));
        const double selfRot = maxAbsDiff(a.rot, coarse.rot);
        std::printf("  h vs 2h: head accelerations %.1e g, head_rot_y %.1e deg\n", selfA / kG, selfRot / kDeg);
        EXPECT_LT(selfA, 0.01 * 0.02 * kG) << "RK4 not converged at h = 10 us";
        EXPECT_LT(selfRot, 0.01 * 0.05 * kDeg) << "RK4 not converged at h = 10 us";
    }
}

// The out-of-catalog mechanisms change the compared channels by more than
// 30 dB noise (3 % of RMS) at a mid-range size: a draw of them is visible.
TEST(NbdlIndependent, OutOfCatalogMechanismsAreVisible) {
    const CaseSpec& cs = nbdl();
    const ModelSpec m = cs.modelFor(cs.default_variant);
    const NbdlInputs in = loadNbdlInputs(cs);
    const std::vector<std::string> compared = {"head_accel_x", "head_accel_z", "head_angaccel_y", "head_rot_y"};
    const NbdlTrace nominal = solveNbdl(m, in, kNone, 1e-5, cs.sim.t_end, outEvery(cs, 1e-5));
    const std::vector<Mechanism> ms = {
        {"out_of_catalog", "coulomb_friction", "", {{"moment", 0.1 * peakAbs(nominal.my)}}, ""},
        {"out_of_catalog", "chin_contact", "", {{"angle", 80}, {"k", 100}}, ""},
    };
    for (const auto& mech : ms) {
        const double c = calcNbdlRmsChange(solveNbdl(m, in, mech, 1e-5, cs.sim.t_end, outEvery(cs, 1e-5)), nominal, compared, 0.2);
        std::printf("%-18s changes the compared channels' RMS by %.1f %%\n", mech.id.c_str(), 100 * c);
        EXPECT_GT(c, 0.03) << mech.id;
    }
}

}  // namespace

namespace {

// Every mechanism drawn (fixed seed, as the bench draws it): visible (its
// RMS change on the case's nine compared channels >= 5 %, the issue's
// floor), except the fixed-size switches base_rotation and gravity_offset,
// which are what they are (11.5 % and 4.2 % measured; the latter moves only
// the three head accelerations, by 1 g): above the 3 % of 30 dB noise.
TEST(NbdlIndependent, DrawsAreVisibleAndInBounds) {
    const CaseSpec& cs = nbdl();
    const ModelSpec m = cs.modelFor(cs.default_variant);
    const NbdlInputs in = loadNbdlInputs(cs);
    std::vector<std::string> compared;
    for (const auto& c : cs.channels)
        if (c.compare) compared.push_back(c.name);
    ASSERT_EQ(compared.size(), 9u) << "the case's compared channels changed: review the truth's channel list";
    const NbdlTrace nominal = solveNbdl(m, in, kNone, 1e-5, cs.sim.t_end, outEvery(cs, 1e-5));
    std::mt19937_64 g(15);
    for (const char* kind : {"in_catalog", "parameter_only", "out_of_catalog"})
        for (const auto& id : listNbdlMechanisms(kind)) {
            const NbdlDraw d = drawNbdl(m, in, id, g, nominal, compared, cs.scoring.t_end);
            std::string ps;
            for (const auto& [n, v] : d.mechanism.params) ps += " " + n + "=" + std::to_string(v);
            std::printf("%-24s RMS change %5.1f %% after %d draw(s):%s\n", id.c_str(), 100 * d.rms_change, d.attempts,
                        ps.c_str());
            const bool fixedSize = id == "base_rotation" || id == "gravity_offset" || id == "t1_motion";
            EXPECT_GE(d.rms_change, fixedSize ? 0.03 : 0.05) << id;
            EXPECT_EQ(d.mechanism.kind, kind) << id;
            for (const auto& [n, v] : d.mechanism.params) EXPECT_TRUE(std::isfinite(v)) << id << " " << n;
        }
}

}  // namespace
