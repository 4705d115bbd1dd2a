// VDT L7's independent truth (tests/common/truth/vdt_truth.h: hand-derived
// planar torso-neck-head equations, own RK4) checked before it is trusted
// as truth for the diagnosis (issue 15):
//  - effect-free, it reproduces neckval's Simbody simulation of both the
//    case's variants (viscoelastic: the slip alone; ball_socket: the two
//    pins alone) on the head channels and the neck's slip and force;
//  - it is converged (h = 10 us against 20 us);
//  - its own equations conserve energy: with every coordinate free and the
//    real pulse, T + V(t) - E(0) equals the explicit work of the moving
//    frame minus the dissipated work, damping off and on;
//  - where a mechanism means the same physics as a catalog effect, the two
//    paths agree (so a wrong verdict is the diagnosis's, not a generator bug).
// Project headers first: glibc <signal.h> (pulled in by gtest) defines a
// macro `si_value`, which spec.h and units.h use as a parameter name.
#include "io/spec_io.h"
#include "model/builder.h"
#include "model/drive.h"
#include "sim/simulate.h"
#include "truth/trial.h"
#include "truth/util.h"
#include "truth/vdt_truth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace neckval;
using namespace neckval::truth;

namespace {

constexpr double kG = 9.80665;
constexpr double kDeg = M_PI / 180.0;

const CaseSpec& l7() {
    static const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/vdt-10gz-l7");
    return cs;
}

const Mechanism kNone{"none", "none", "none", {}, ""};

// The effect-free truth against Simbody (rk-merson at the case's accuracy
// 1e-5, whose error test_declared_accuracy measured at 0.005 % on
// head_accel_z). Bands: 0.02 g on head_accel_z (0.13 % of the 15 g peak:
// the pulse is linear between samples here and exactly integrated there,
// and the two integrators' errors add), 0.01 deg on the head rotation
// (ball_socket turns < 1 deg), 0.01 mm on the slip and 1 N on its force
// (0.1 % of a ~1 kN peak).
TEST(VdtIndependent, EffectFreeMatchesSimbodyOnBothVariants) {
    const VdtPulse pulse = loadVdtPulse(l7());
    const BaseDrive drive = loadDrive(l7());
    for (const std::string variant : {"viscoelastic", "ball_socket"}) {
        const ModelSpec m = l7().modelFor(variant);
        SimbodyModel model(m, drive);
        const Series sim = simulate(model, l7().sim, l7().channels);
        const int every = static_cast<int>(std::lround(l7().sim.output_dt / 1e-5));
        const VdtTrace tr = solveVdt(m, pulse, kNone, 1e-5, l7().sim.t_end, every);
        const VdtTrace coarse = solveVdt(m, pulse, kNone, 2e-5, l7().sim.t_end, every / 2);
        ASSERT_EQ(sim.t.size(), tr.t.size()) << variant;
        for (size_t k = 0; k < tr.t.size(); k += 500) EXPECT_NEAR(sim.t[k], tr.t[k], 1e-12);
        const double dAz = maxAbsDiff(sim.get("head_accel_z").values, tr.az);
        const double dAx = maxAbsDiff(sim.get("head_accel_x").values, tr.ax);
        const double dRot = maxAbsDiff(sim.get("head_rotation").values, tr.rot);
        const double dSl = maxAbsDiff(sim.get("neck_slide").values, tr.slide);
        const double dF = maxAbsDiff(sim.get("neck_force").values, tr.force);
        const double selfAz = maxAbsDiff(coarse.az, tr.az), selfRot = maxAbsDiff(coarse.rot, tr.rot);
        std::printf(
            "%s: max |truth - Simbody| head_accel_z %.2e g (peak %.3f g), head_accel_x %.2e g, head_rotation %.2e deg "
            "(peak %.3f deg), neck_slide %.2e mm (peak %.2f mm), neck_force %.3f N (peak %.0f N); self-check h vs 2h: "
            "%.1e g, %.1e deg\n",
            variant.c_str(), dAz / kG, peakAbs(tr.az) / kG, dAx / kG, dRot / kDeg, peakAbs(tr.rot) / kDeg, dSl * 1e3,
            peakAbs(tr.slide) * 1e3, dF, peakAbs(tr.force), selfAz / kG, selfRot / kDeg);
        EXPECT_LT(dAz, 0.02 * kG) << variant;
        EXPECT_LT(dAx, 0.02 * kG) << variant;
        EXPECT_LT(dRot, 0.01 * kDeg) << variant;
        EXPECT_LT(dSl, 1e-5) << variant;
        EXPECT_LT(dF, 1.0) << variant;
        // Converged far below those bands: RK4's error at 2h is 16x that at h.
        EXPECT_LT(selfAz, 1e-3 * kG) << variant;
        EXPECT_LT(selfRot, 1e-4 * kDeg) << variant;
    }
    // The variants are what the case says: viscoelastic slips, ball_socket turns.
    EXPECT_GT(peakAbs(solveVdt(l7().modelFor("viscoelastic"), pulse, kNone).slide), 1e-3);
    EXPECT_GT(peakAbs(solveVdt(l7().modelFor("ball_socket"), pulse, kNone).rot), 0.05 * kDeg);
}

// The truth's own equations, every coordinate free (the three-body system),
// driven by the real pulse: d(T + V)/dt = dV/dt|explicit - P_dissipated
// with V = -sum m g_eff(t).r + the laws' elastic energies. Both integrals
// are RK4 states, so the balance holds to the integrator's error: 1e-6 of
// the largest |T + V| (about a joule here; RK4 at h = 10 us makes ~1e-9).
TEST(VdtIndependent, EnergyBalanceOfTheTruthsOwnEquations) {
    const VdtPulse pulse = loadVdtPulse(l7());
    for (const bool damped : {false, true}) {
        ModelSpec m = l7().modelFor("viscoelastic");
        for (auto& b : m.bodies) b.locked.clear();
        // A softer flexure (x 0.05) so that the pins turn by degrees, not hundredths.
        for (const char* p : {"NP.k1", "NP.k2", "HN.k1", "HN.k2"}) m.setParam(p, m.params.at(p).value[0] * 0.05, {"derived", "test"});
        if (!damped)
            for (const char* p : {"NP.c", "HN.c", "NP.slip_c1"}) m.setParam(p, 0.0, {"derived", "test: damping off"});
        const VdtTrace tr = solveVdt(m, pulse, kNone);
        double worst = 0;
        const double scale = std::max(peakAbs(tr.energy), 1.0);
        for (size_t k = 0; k < tr.t.size(); ++k)
            worst = std::max(worst, std::abs(tr.energy[k] - tr.energy[0] - tr.work_explicit[k] + tr.dissipated[k]));
        std::printf("%s: energy balance residual %.2e J of |T + V| up to %.3g J; dissipated %.3g J; rotation %.2f deg\n",
                    damped ? "damped" : "undamped", worst, scale, tr.dissipated.back(), peakAbs(tr.rot) / kDeg);
        EXPECT_LT(worst, 1e-6 * scale) << (damped ? "damped" : "undamped");
        if (!damped) EXPECT_EQ(tr.dissipated.back(), 0.0);
        else EXPECT_GT(tr.dissipated.back(), 1e-3 * scale);
        EXPECT_GT(peakAbs(tr.rot), 0.5 * kDeg) << "the pins must move for the check to see them";
    }
}

// Same physics, two paths: the catalog's effect through Simbody
// (simulateCatalogVdt) against this truth's definition, at a fixed mid-range
// size. Band: 0.05 g on head_accel_z (2.5 x the effect-free band: the
// time-varying parameters are evaluated per step by both), well under the
// 5 % of RMS (about 0.2 g) that a draw must change.
TEST(VdtIndependent, SameFormMechanismsAgreeWithTheCatalog) {
    const VdtPulse pulse = loadVdtPulse(l7());
    const BaseDrive drive = loadDrive(l7());
    const ModelSpec m = l7().modelFor(l7().default_variant);
    const std::vector<Mechanism> ms = {
        {"in_catalog", "stiffness_decay", "", {{"t0", 60}, {"ratio", 0.4}, {"tau", 10}}, ""},
        {"in_catalog", "damping_ramp", "", {{"factor", 4}, {"t0", 100}}, ""},
        {"in_catalog", "quadratic_damping", "", {{"c2", 300}}, ""},
        {"in_catalog", "time_offset", "", {{"dt", 4}}, ""},
        {"in_catalog", "gravity_offset", "", {}, ""},
        {"in_catalog", "added_head_mass", "", {{"mass", 1.0}, {"dx", 20}}, ""},
    };
    const VdtTrace nominal = solveVdt(m, pulse, kNone);
    for (const auto& mech : ms) {
        const VdtTrace a = solveVdt(m, pulse, mech);
        const std::vector<double> b = simulateCatalogVdt(l7(), drive, mech);
        ASSERT_EQ(a.az.size(), b.size()) << mech.id;
        const double d = maxAbsDiff(a.az, b);
        std::printf("%-18s max |head_accel_z independent - catalog| = %.4f g; the mechanism changes the RMS by %.1f %%\n",
                    mech.id.c_str(), d / kG, 100 * calcVdtRmsChange(a, nominal));
        EXPECT_LT(d, 0.05 * kG) << mech.id;
    }
}

// The out-of-catalog mechanisms change the compared channel by more than
// 30 dB noise (3 % of RMS) at a mid-range size: a draw of them is visible.
TEST(VdtIndependent, OutOfCatalogMechanismsAreVisible) {
    const VdtPulse pulse = loadVdtPulse(l7());
    const ModelSpec m = l7().modelFor(l7().default_variant);
    const VdtTrace nominal = solveVdt(m, pulse, kNone);
    double xPk = 0, fPk = 0;
    for (size_t k = 0; k < nominal.slide.size(); ++k)
        if (-nominal.slide[k] > xPk) xPk = -nominal.slide[k], fPk = nominal.force[k];
    const std::vector<Mechanism> ms = {
        {"out_of_catalog", "coulomb_friction", "", {{"force", 0.05 * peakAbs(nominal.force)}}, ""},
        {"out_of_catalog", "slip_stop", "", {{"depth", 0.75 * xPk * 1e3}, {"k", 2 * fPk / xPk}}, ""},
        {"out_of_catalog", "rotation_free", "", {{"factor", 0.03}}, ""},
    };
    for (const auto& mech : ms) {
        const double c = calcVdtRmsChange(solveVdt(m, pulse, mech), nominal);
        std::printf("%-18s changes head_accel_z's RMS by %.1f %%\n", mech.id.c_str(), 100 * c);
        EXPECT_GT(c, 0.03) << mech.id;
    }
}

}  // namespace
