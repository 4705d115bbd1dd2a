// The measured T1 motion as input ([[input.extra]]): the de Jager base
// driven along lab x by the case's pulse, along lab z by a second table
// and pitched about lab y through the T1 origin by a third. Checked against
// closed forms computed here, apart from the drive's code: each table is
// linear between samples, so its exact double integral is a piecewise
// cubic (summed below); the T1 origin must follow (X(t), Z(t)) exactly and
// T1's centre of mass, c = 9.2 mm above the origin in T1's frame with T1
// at rest at a = 25.75 deg about y (seed 002 Table 1), must follow
// (X + c (sin(a + th) - sin a), Z + c (cos(a + th) - cos a)), th(t) the
// double integral of the angular table. The neck's response does not
// enter: the base's motion is prescribed.
// Project headers first: glibc <signal.h> defines the macro si_value.
#include "io/spec_io.h"
#include "model/builder.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/double_integral.h"

namespace neckval {
namespace {

namespace fs = std::filesystem;

const std::vector<double> kT = {0, 0.02, 0.05, 0.08, 0.12, 0.16, 0.20, 0.25};
const std::vector<double> kAx = {0, -40, -150, -220, -90, -20, 0, 0};  // m/s^2
const std::vector<double> kAz = {0, 15, 40, -30, -10, 5, 0, 0};        // m/s^2
const std::vector<double> kAl = {0, 60, 200, 90, -150, -120, 0, 0};    // rad/s^2

// Exact double integral from rest of a table on kT (common/double_integral.h).
double calcDoubleIntegral(const std::vector<double>& a, double t) { return testing::calcDoubleIntegral(kT, a, t); }

std::string columnLine(size_t i) {
    return std::to_string(kT[i]) + "," + std::to_string(kAx[i]) + "," + std::to_string(kAz[i]) + "," +
           std::to_string(kAl[i]) + "\n";
}

// A case on the shipped de Jager model, written inline; `variants` lists
// the variants the extra motions apply to.
fs::path writeCase(const std::string& name, const std::string& extra_variants) {
    const fs::path dir = fs::temp_directory_path() / ("neckval_base_motion_" + name);
    fs::create_directories(dir / "input");
    std::ofstream csv(dir / "input" / "t1.csv");
    csv << "# test tables\ntime [s],ax [m/s^2],az [m/s^2],alpha [rad/s^2]\n";
    for (size_t i = 0; i < kT.size(); ++i) csv << columnLine(i);
    csv.close();
    const std::string model = (fs::path(NECKVAL_SOURCE_DIR) / "models" / "dejager-10body.toml").string();
    std::ofstream(dir / "case.toml") << R"([case]
id = "base-motion"
title = "base motion test"
seed = "002_0f09ddbd99ea5c6d.txt"
model = ")" + model + R"("
[input]
file = "input/t1.csv"
column = "ax"
kind = "translational"
drives = "T2"
measure = "kinematic"
initial_speed = { value = 0.0, unit = "m/s", kind = "assumed", source = "test" }
direction = 1
sign_convention = "test"
provenance = { kind = "assumed", source = "test table" }
[[input.extra]]
motion = "translation"
axis = [0, 0, 1]
file = "input/t1.csv"
column = "az"
variants = )" + extra_variants + R"(
sign_convention = "test"
provenance = { kind = "assumed", source = "test table" }
[[input.extra]]
motion = "rotation_y"
pivot = "T1"
file = "input/t1.csv"
column = "alpha"
variants = )" + extra_variants + R"(
sign_convention = "test"
provenance = { kind = "assumed", source = "test table" }
[simulation]
t_end = { value = 0.2, unit = "s" }
[[channel]]
name = "t1_origin_x"
quantity = "displacement_lab"
body = "T1"
point = "origin"
component = "x"
unit = "m"
convention = "test"
[variant.moved]
description = "x, z and pitch"
[variant.x_only]
description = "x only"
)";
    return dir;
}

struct Probe {
    std::string body, point, component;
};

// The lab displacement of body points at time t, simulated.
std::vector<double> probeAt(const CaseSpec& cs, const std::string& variant, double t, const std::vector<Probe>& probes) {
    SimbodyModel model(cs.modelFor(variant), loadDrive(cs));
    SimTK::RungeKuttaMersonIntegrator integ(model.getSystem());
    integ.setAccuracy(1e-8);
    integ.initialize(model.makeInitialState());
    for (int tries = 0; integ.getTime() < t - 1e-14 && tries < 10; ++tries) integ.stepTo(t);
    std::vector<double> out;
    for (const auto& p : probes) {
        ChannelSpec ch;
        ch.name = p.body + "_" + p.component;
        ch.quantity = "displacement_lab";
        ch.body = p.body;
        ch.point = p.point;
        ch.component = p.component;
        out.push_back(model.calcChannel(integ.getState(), ch));
    }
    return out;
}

TEST(BaseMotion, T1OriginAndCentreFollowTheClosedForms) {
    const fs::path dir = writeCase("moved", "[\"moved\"]");
    const CaseSpec cs = loadCase(dir.string());
    const double a = 25.75 * M_PI / 180, c = 0.0092;
    for (double t : {0.05, 0.11, 0.19}) {
        const auto d = probeAt(cs, "moved", t,
                               {{"T1", "origin", "x"}, {"T1", "origin", "z"}, {"T1", "com", "x"}, {"T1", "com", "z"}});
        const double X = calcDoubleIntegral(kAx, t), Z = calcDoubleIntegral(kAz, t), th = calcDoubleIntegral(kAl, t);
        // 1e-9 m: the drive integrates the tables exactly; a pivot off the
        // T1 origin by 1 mm would move the origin by ~th mm, a sign error
        // of th by 2 c sin(th), both far above.
        EXPECT_NEAR(d[0], X, 1e-9) << "t = " << t;
        EXPECT_NEAR(d[1], Z, 1e-9) << "t = " << t;
        EXPECT_NEAR(d[2], X + c * (std::sin(a + th) - std::sin(a)), 1e-9) << "t = " << t << ", th = " << th;
        EXPECT_NEAR(d[3], Z + c * (std::cos(a + th) - std::cos(a)), 1e-9) << "t = " << t << ", th = " << th;
    }
    // The variant not named keeps the seed's x slide alone.
    const auto d = probeAt(cs, "x_only", 0.11, {{"T1", "com", "x"}, {"T1", "com", "z"}});
    EXPECT_NEAR(d[0], calcDoubleIntegral(kAx, 0.11), 1e-9);
    EXPECT_NEAR(d[1], 0.0, 1e-9);
    fs::remove_all(dir);
}

TEST(BaseMotion, RunInputReplacesEveryInputFile) {
    const fs::path dir = writeCase("run", "[\"moved\"]");
    // A run's own input: the same columns, doubled.
    std::ofstream csv(dir / "input" / "run1.csv");
    csv << "# run 1\ntime [s],ax [m/s^2],az [m/s^2],alpha [rad/s^2]\n";
    for (size_t i = 0; i < kT.size(); ++i)
        csv << kT[i] << "," << 2 * kAx[i] << "," << 2 * kAz[i] << "," << 2 * kAl[i] << "\n";
    csv.close();
    const CaseSpec run = withRunInput(loadCase(dir.string()), "input/run1.csv");
    const auto d = probeAt(run, "moved", 0.11, {{"T1", "origin", "x"}, {"T1", "origin", "z"}});
    EXPECT_NEAR(d[0], 2 * calcDoubleIntegral(kAx, 0.11), 1e-9);  // linear in the table: exactly doubled
    EXPECT_NEAR(d[1], 2 * calcDoubleIntegral(kAz, 0.11), 1e-9);
    fs::remove_all(dir);
}

TEST(BaseMotion, AnExtraNamingAnUnknownVariantIsRefusedAtItsLine) {
    const fs::path dir = writeCase("bad", "[\"moveed\"]");
    try {
        (void)loadCase(dir.string());
        ADD_FAILURE() << "loaded";
    } catch (const SpecError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("case.toml:"), std::string::npos) << m;
        EXPECT_NE(m.find("input.extra[0].variants"), std::string::npos) << m;
        EXPECT_NE(m.find("'moveed' is not a variant"), std::string::npos) << m;
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace neckval
