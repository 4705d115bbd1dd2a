// VDT B9's independent truth (tests/common/truth/vdt_b9_truth.h: Lagrange's
// equations of the torso-neck-head system derived by hand, a 3/8-rule RK4)
// checked before it is trusted as truth for the diagnosis (issue 15):
//  - effect-free, it reproduces neckval's Simbody simulation of the case's
//    diagnosed variant table_4_2 (NP turns and slips, HN locked) and of
//    table_4_1 (all three coordinates free: the head/neck terms of the
//    equations) on the compared channels and the neck's slip and force;
//  - it is converged (h = 10 us against 20 us);
//  - its equations conserve energy in the world frame: with every
//    coordinate free and the real pulse from the case's impact speed,
//    E(t) - E(0) = (work of the torso on the neck) - (dissipated work) +
//    (work of a time-varying stiffness), damping off and on, with each
//    out-of-catalog force (friction, stop, v|v| on the pin) in turn;
//  - where a mechanism means the same physics as a catalog effect, the two
//    paths agree (a wrong verdict is then the diagnosis's, not a generator bug);
//  - the out-of-catalog mechanisms are visible above lab noise at mid size.
// Project headers first: glibc <signal.h> (pulled in by gtest) defines a
// macro `si_value`, which spec.h and units.h use as a parameter name.
#include "io/spec_io.h"
#include "model/builder.h"
#include "model/drive.h"
#include "sim/simulate.h"
#include "truth/trial.h"
#include "truth/util.h"
#include "truth/vdt_b9_truth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

using namespace neckval;
using namespace neckval::truth;

namespace {

constexpr double kG = 9.80665;
constexpr double kDeg = M_PI / 180.0;

const CaseSpec& b9() {
    static const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/vdt-10gz-b9");
    return cs;
}
double torsoV0() { return b9().input.direction * b9().input.initial_speed; }

const Mechanism kNone{"none", "none", "none", {}, ""};

// The effect-free truth against Simbody (rk-merson at the case's accuracy
// 1e-7). Band per channel: 0.02 % of its peak, the error the case declares
// for Simbody at that accuracy (within 0.02 % of a 1e-9 run on every
// channel: test_declared_accuracy); this truth's own error is far below
// (h against 2h). Both read the same pulse samples: linear between them
// here, the drive's exact integral of the same linear interpolant there.
TEST(VdtB9Independent, EffectFreeMatchesSimbody) {
    const VdtPulse pulse = loadVdtPulse(b9());
    const BaseDrive drive = loadDrive(b9());
    const CaseSpec cs = asVdtB9Diagnosed(b9());
    for (const std::string variant : {"table_4_2", "table_4_1"}) {
        const ModelSpec m = cs.modelFor(variant);
        SimbodyModel model(m, drive);
        const Series sim = simulate(model, cs.sim, cs.channels);
        const int every = static_cast<int>(std::lround(cs.sim.output_dt / 1e-5));
        const B9Trace tr = solveB9(m, pulse, kNone, torsoV0(), 1e-5, cs.sim.t_end, every);
        const B9Trace coarse = solveB9(m, pulse, kNone, torsoV0(), 2e-5, cs.sim.t_end, every / 2);
        ASSERT_EQ(sim.t.size(), tr.t.size()) << variant;
        for (size_t k = 0; k < tr.t.size(); k += 500) EXPECT_NEAR(sim.t[k], tr.t[k], 1e-12);
        const double dAz = maxAbsDiff(sim.get("head_accel_z").values, tr.az);
        const double dAx = maxAbsDiff(sim.get("head_accel_x").values, tr.ax);
        const double dRot = maxAbsDiff(sim.get("head_rotation").values, tr.rot);
        const double dSl = maxAbsDiff(sim.get("neck_slide").values, tr.slide);
        const double dF = maxAbsDiff(sim.get("neck_force").values, tr.force);
        const double selfAz = maxAbsDiff(coarse.az, tr.az), selfAx = maxAbsDiff(coarse.ax, tr.ax),
                     selfRot = maxAbsDiff(coarse.rot, tr.rot);
        std::printf(
            "%s: max |truth - Simbody| head_accel_z %.2e g (peak %.3f g), head_accel_x %.2e g (peak %.3f g), "
            "head_rotation %.2e deg (peak %.3f deg), neck_slide %.2e mm (peak %.2f mm), neck_force %.3f N (peak %.0f N); "
            "self-check h vs 2h: %.1e g, %.1e g, %.1e deg\n",
            variant.c_str(), dAz / kG, peakAbs(tr.az) / kG, dAx / kG, peakAbs(tr.ax) / kG, dRot / kDeg,
            peakAbs(tr.rot) / kDeg, dSl * 1e3, peakAbs(tr.slide) * 1e3, dF, peakAbs(tr.force), selfAz / kG,
            selfAx / kG, selfRot / kDeg);
        constexpr double kDeclared = 2e-4;
        EXPECT_LT(dAz, kDeclared * peakAbs(tr.az)) << variant;
        EXPECT_LT(dAx, kDeclared * peakAbs(tr.ax)) << variant;
        EXPECT_LT(dRot, kDeclared * peakAbs(tr.rot)) << variant;
        EXPECT_LT(dSl, kDeclared * peakAbs(tr.slide)) << variant;
        EXPECT_LT(dF, kDeclared * peakAbs(tr.force)) << variant;
        // Converged far below those bands: a fourth-order error at 2h is 16x that at h.
        EXPECT_LT(selfAz, 1e-3 * kG) << variant;
        EXPECT_LT(selfAx, 1e-3 * kG) << variant;
        EXPECT_LT(selfRot, 1e-4 * kDeg) << variant;
        // What the variant is: the head turns (table_4_2: NP alone, 0.21 deg; table_4_1: both
        // pins, 5.6 deg) and the neck slips by millimetres (16.5 and 38 mm).
        EXPECT_GT(peakAbs(tr.rot), 0.1 * kDeg) << variant;
        EXPECT_GT(peakAbs(tr.slide), 1e-3) << variant;
    }
}

// The time_varying variants' c(t) and NPs1(t) are not in the truth's
// equations: it refuses them instead of solving them as constants.
TEST(VdtB9Independent, RefusesTimeVaryingLaws) {
    const VdtPulse pulse = loadVdtPulse(b9());
    EXPECT_THROW(solveB9(b9().modelFor("time_varying"), pulse, kNone), std::invalid_argument);
}

// The truth's own equations, every coordinate free (table_4_1), driven by
// the real pulse from the case's impact speed: E(t) - E(0) = W_input -
// W_dissipated + W_parameter, all three integrals RK4 states. Band: 1e-9 of
// the largest |E - E(0)| swing (~300 J: the falling torso carries ~270 J
// of kinetic energy that the balance must cancel); the smooth runs close to
// ~1e-13 of it, the stop's kink (a force continuous, its slope not) to 7e-11.
TEST(VdtB9Independent, EnergyBalanceInTheWorldFrame) {
    const VdtPulse pulse = loadVdtPulse(b9());
    struct Run {
        std::string label;
        bool damped;
        Mechanism mech;
    };
    const std::vector<Run> runs = {
        {"undamped", false, kNone},
        {"damped", true, kNone},
        {"friction", true, {"out_of_catalog", "coulomb_friction", "", {{"force", 40}}, ""}},
        {"stop", true, {"out_of_catalog", "slip_stop", "", {{"depth", 3}, {"k", 5e5}}, ""}},
        {"pin v|v|", true, {"out_of_catalog", "pin_quadratic_damping", "", {{"c2", 50}}, ""}},
        {"stiffness decay", true, {"in_catalog", "stiffness_decay", "", {{"t0", 60}, {"ratio", 0.3}, {"tau", 10}}, ""}},
    };
    for (const auto& run : runs) {
        ModelSpec m = b9().modelFor("table_4_1");
        for (auto& b : m.bodies) b.locked.clear();
        if (!run.damped)
            for (const char* p : {"NP.c", "HN.c", "NP.slip_c1"}) m.setParam(p, 0.0, {"derived", "test: damping off"});
        const B9Trace tr = solveB9(m, pulse, run.mech, torsoV0());
        double worst = 0, swing = 0;
        for (size_t k = 0; k < tr.t.size(); ++k) {
            swing = std::max(swing, std::abs(tr.energy[k] - tr.energy[0]));
            worst = std::max(worst, std::abs(tr.energy[k] - tr.energy[0] - tr.work_input[k] + tr.dissipated[k] -
                                             tr.work_parameter[k]));
        }
        std::printf(
            "%-16s energy balance residual %.2e J of a %.4g J swing (E0 %.4g J); input %.4g J, dissipated "
            "%.4g J, parameter %.3g J; rotation %.2f deg, slide %.2f mm\n",
            run.label.c_str(), worst, swing, tr.energy[0], tr.work_input.back(), tr.dissipated.back(),
            tr.work_parameter.back(), peakAbs(tr.rot) / kDeg, peakAbs(tr.slide) * 1e3);
        EXPECT_LT(worst, 1e-9 * swing) << run.label;
        EXPECT_GT(std::abs(tr.work_input.back()), 1.0) << run.label;
        if (!run.damped) {
            EXPECT_EQ(tr.dissipated.back(), 0.0);
        } else {
            EXPECT_GT(tr.dissipated.back(), 0.1) << run.label;
        }
        if (run.mech.id == "stiffness_decay") {
            EXPECT_GT(std::abs(tr.work_parameter.back()), 0.1);
        }
        EXPECT_GT(peakAbs(tr.rot), 0.5 * kDeg) << "the pins must move for the check to see them";
    }
}

// Same physics, two paths: the catalog's effect through Simbody
// (simulateCatalogVdtB9) against this truth's definition, at a mid-range
// size, on the three compared channels. Bands: 0.05 g and 0.01 deg, under
// the 5 % of RMS a draw must change (about 0.3 g on head_accel_z). Measured:
// <= 0.002 g except added_head_mass, 0.011 g, which is where the sensor is:
// the catalog moves the head's com (where the head channels are read) to
// the recombined centre, 3.5 mm forward for 1 kg at 20 mm, while this truth
// reads the head's own cg, where the accelerometer stays.
TEST(VdtB9Independent, SameFormMechanismsAgreeWithTheCatalog) {
    const VdtPulse pulse = loadVdtPulse(b9());
    const BaseDrive drive = loadDrive(b9());
    const CaseSpec cs = asVdtB9Diagnosed(b9());
    const ModelSpec m = cs.modelFor(cs.default_variant);
    const std::vector<Mechanism> ms = {
        {"in_catalog", "stiffness_decay", "", {{"t0", 60}, {"ratio", 0.4}, {"tau", 10}}, ""},
        {"in_catalog", "damping_ramp", "", {{"factor", 4}, {"t0", 100}}, ""},
        {"in_catalog", "quadratic_damping", "", {{"c2", 300}}, ""},
        {"in_catalog", "time_offset", "", {{"dt", 4}}, ""},
        {"in_catalog", "gravity_offset", "", {}, ""},
        {"in_catalog", "added_head_mass", "", {{"mass", 1.0}, {"dx", 20}}, ""},
    };
    const B9Trace nominal = solveB9(m, pulse, kNone);
    for (const auto& mech : ms) {
        const B9Trace a = solveB9(m, pulse, mech);
        const auto b = simulateCatalogVdtB9(b9(), drive, mech);
        ASSERT_EQ(a.az.size(), b.at(0).size()) << mech.id;
        const double dz = maxAbsDiff(a.az, b[0]), dx = maxAbsDiff(a.ax, b[1]), dr = maxAbsDiff(a.rot, b[2]);
        std::printf(
            "%-18s max |independent - catalog| head_accel_z %.4f g, head_accel_x %.4f g, head_rotation %.5f "
            "deg; the mechanism changes the RMS by %.1f %%\n",
            mech.id.c_str(), dz / kG, dx / kG, dr / kDeg, 100 * calcB9RmsChange(a, nominal));
        EXPECT_LT(dz, 0.05 * kG) << mech.id;
        EXPECT_LT(dx, 0.05 * kG) << mech.id;
        EXPECT_LT(dr, 0.01 * kDeg) << mech.id;
    }
}

// The out-of-catalog mechanisms change the compared channels by more than
// 30 dB noise (3 % of RMS) at a mid-range size: a draw of them is visible.
TEST(VdtB9Independent, OutOfCatalogMechanismsAreVisible) {
    const VdtPulse pulse = loadVdtPulse(b9());
    const ModelSpec m = b9().modelFor(b9().default_variant);
    const B9Trace nominal = solveB9(m, pulse, kNone);
    double xPk = 0, fPk = 0;
    for (size_t k = 0; k < nominal.slide.size(); ++k)
        if (-nominal.slide[k] > xPk) xPk = -nominal.slide[k], fPk = nominal.force[k];
    const double cNP = m.params.at("NP.c").value.at(0);
    const std::vector<Mechanism> ms = {
        {"out_of_catalog", "coulomb_friction", "", {{"force", 0.05 * peakAbs(nominal.force)}}, ""},
        {"out_of_catalog", "slip_stop", "", {{"depth", 0.75 * xPk * 1e3}, {"k", 2 * fPk / xPk}}, ""},
        {"out_of_catalog", "head_neck_free", "", {{"factor", 0.07}}, ""},
        {"out_of_catalog", "pin_quadratic_damping", "", {{"c2", 5 * cNP / peakAbs(nominal.rate)}}, ""},
    };
    for (const auto& mech : ms) {
        const double c = calcB9RmsChange(solveB9(m, pulse, mech), nominal);
        std::printf("%-22s changes the compared channels' RMS by %.1f %%\n", mech.id.c_str(), 100 * c);
        EXPECT_GT(c, 0.03) << mech.id;
    }
}

}  // namespace
