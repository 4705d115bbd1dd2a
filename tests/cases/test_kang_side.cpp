// The Kang 2018 side case (cases/kang2018-side), on its own files:
//  - the settled start: every variant starts from the passive neck's static
//    equilibrium under gravity (model/equilibrium.h), as the specimen sat on
//    the sled before the pulse. At t = 0 the zeroed base load and the head's
//    kinematic acceleration must then be zero; from the unloaded nominal
//    pose they are not (the head falls onto the neck: 62 N and 1.0 g at
//    t = 0, measured before the cases asked for the equilibrium);
//  - the data's base force Fy against momentum: the mean's impulse over the
//    digitised span is far below what any specimen mass moving with the
//    stated sled pulse needs (the README's finding; read here from the
//    committed reference and input files, not from the converter);
//  - where the load cell sits fore and aft: the oblique data's Mz / Fy early
//    in the pulse is the horizontal lever of what the cell accelerates, and
//    the model's about `kang_load_cell` must match it.
// Project headers first: glibc <signal.h> defines the macro si_value.
#include "io/csv.h"
#include "io/spec_io.h"
#include "pipeline/run_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace neckval {
namespace {

const std::string kCase = std::string(NECKVAL_SOURCE_DIR) + "/cases/kang2018-side";

double trapz(const std::vector<double>& t, const std::vector<double>& y, double t_end) {
    double s = 0;
    for (size_t i = 1; i < t.size() && t[i] <= t_end + 1e-12; ++i) s += 0.5 * (t[i] - t[i - 1]) * (y[i] + y[i - 1]);
    return s;
}

TEST(KangSide, SettledStartHasNoStartTransient) {
    const CaseSpec cs = loadCase(kCase);
    const VariantResult vr = runVariant(cs, nullptr, "passive", {}, nullptr);
    ASSERT_TRUE(vr.ok) << vr.failure;
    ASSERT_TRUE(vr.equilibrium.has_value()) << "the passive variant must ask for the gravity equilibrium";
    EXPECT_TRUE(vr.equilibrium->converged);
    // Newton reaches round-off (about 1e-13 N on loads of 72 N); 1e-6 N is
    // far below anything a load cell resolves.
    EXPECT_LT(vr.equilibrium->residual_force, 1e-6);
    EXPECT_LT(vr.equilibrium->residual_moment, 1e-6);
    // The settled head sags a little under its weight: a few degrees, not tens
    // (measured 2.6 deg, 5.9 mm; a runaway solve would move it far).
    EXPECT_GT(vr.equilibrium->head_rotation, 0.001);
    EXPECT_LT(vr.equilibrium->head_rotation, 0.2);
    // At t = 0 the zeroed cell reads the specimen's weight minus itself and
    // the head does not accelerate. Tolerances 1e-6 N and 1e-6 m/s^2: the
    // equilibrium's residual acceleration (round-off, ~1e-12); the unsettled
    // start read 62 N and 9.8 m/s^2 here.
    EXPECT_NEAR(vr.series.get("base_force_z").values.at(0), 0.0, 1e-6);
    EXPECT_NEAR(vr.series.get("base_force_y").values.at(0), 0.0, 1e-6);
    EXPECT_NEAR(vr.series.get("head_accel_z").values.at(0), 0.0, 1e-6);
}

TEST(KangSide, MeasuredLateralForceCarriesLittleOfTheSpecimensMomentum) {
    const CsvTable ref = readCsv(kCase + "/reference/mean.csv");
    const CsvTable sled = readCsv(kCase + "/input/sled_accel.csv");
    const double t_end = 0.195;                                                          // s, the digitised curves' common span
    const double impulse = trapz(ref.time(), ref.column("base_force_y").values, t_end);  // N s
    const double v_sled = trapz(sled.time(), sled.column("sled_accel").values, t_end);   // m/s
    // The stated pulse leaves the sled at 3.2 m/s at 195 ms (3.90 m/s at 68 ms).
    EXPECT_NEAR(v_sled, 3.22, 0.02);
    // A specimen of mass m that ends moving with the sled needs m v of
    // impulse from the cell (the ring's pull aside). For the lightest
    // plausible specimen above the cell (a 4 kg head alone: the model's
    // head-neck above T1 is 6.35 kg) that is 12.9 N s; the mean delivers 0.6 N s. A
    // factor of 5 margin keeps the test about the finding, not the digits.
    const double m_min = 4.0;  // kg, assumed lower bound (a head without a neck)
    EXPECT_LT(impulse, m_min * v_sled / 5) << "impulse " << impulse << " N s";
    // The first lobe alone (0-50 ms) is 8.4 N s: the cell does push the
    // specimen along the sled, then pulls most of it back (-250 N at 80 ms).
    EXPECT_GT(trapz(ref.time(), ref.column("base_force_y").values, 0.050), 5.0);
}

// Over 10-30 ms of the oblique test the head has not moved (|ay| under
// 1.3 g), so Mz / Fy at the cell is the horizontal lever of the neck's mass
// about the cell's vertical: data 18.0-25.5 mm. The passive model about
// kang_load_cell (under T1's origin) gives 18.7-29.7 mm; about the point 33
// mm behind T1, where the stated head cg offset had put the cell, 51.8-62.7
// mm. Tolerance 6 mm on the mean difference: about twice what a digitising
// error of 0.1 N m on Mz (0.6-5 N m here) makes of the lever at 10 ms.
TEST(KangOblique, LoadCellSitsWhereTheDatasMzOverFyPutsIt) {
    const std::string dir = std::string(NECKVAL_SOURCE_DIR) + "/cases/kang2018-oblique";
    const CsvTable ref = readCsv(dir + "/reference/mean.csv");
    const CaseSpec cs = loadCase(dir);
    const VariantResult vr = runVariant(cs, nullptr, "passive", {}, nullptr);
    ASSERT_TRUE(vr.ok) << vr.failure;
    auto at = [](const std::vector<double>& t, const std::vector<double>& y, double when) {
        size_t k = 0;
        while (k + 1 < t.size() && std::abs(t[k + 1] - when) < std::abs(t[k] - when)) ++k;
        return y[k];
    };
    const auto& mz = ref.column("base_moment_z").values;
    const auto& fy = ref.column("base_force_y").values;
    const auto& t_sim = vr.series.t;
    const auto& mz_sim = vr.series.get("base_moment_z").values;
    const auto& fy_sim = vr.series.get("base_force_y").values;
    double sum = 0;
    int n = 0;
    for (double when = 0.010; when < 0.0301; when += 0.005, ++n) {
        const double lever_data = at(ref.time(), mz, when) / at(ref.time(), fy, when);  // m
        const double lever_model = at(t_sim, mz_sim, when) / at(t_sim, fy_sim, when);
        std::printf("t %.0f ms: Mz/Fy data %.1f mm, model %.1f mm\n", when * 1e3, lever_data * 1e3, lever_model * 1e3);
        EXPECT_GT(lever_data, 0.010);  // the data's sign convention: Mz and Fy rise together
        sum += std::abs(lever_model - lever_data);
    }
    EXPECT_LT(sum / n, 0.006) << "mean |model - data| lever " << sum / n * 1e3 << " mm";
}

// The case page's parameter-set line gives a value-mode parameter in the
// unit its bounds are declared in: the zone width in deg (the file stores
// rad: 0.1204 +/- 0.031), as the page's parameter table does.
TEST(KangSide, ParameterSetLineUsesTheDeclaredUnit) {
    const CaseSpec cs = loadCase(kCase);
    const VariantSpec& v = cs.variant("calibrated_side_stiffening");
    ASSERT_TRUE(v.param_set.has_value());
    bool found = false;
    for (const auto& x : v.param_set->values)
        if (x.rfind("zone_width = ", 0) == 0) {
            found = true;
            EXPECT_EQ(x, "zone_width = 6.897 +/- 1.8 (deg)");
        }
    EXPECT_TRUE(found);
}

}  // namespace
}  // namespace neckval
