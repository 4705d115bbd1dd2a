// The Kang 2018 twist case (cases/kang2018-twist), on its own files:
//  - the turn's axis: the case states it as the line from T1's origin to
//    the head's (C0-C1) at rest, derived from seed 002 Table 1; read back
//    here from the assembled model, so a change of the geometry cannot
//    leave the case turning the neck about a stale axis;
//  - the input: the drive's rotation against the DIGITISED measured
//    rotation (an input check, not a model result: the case does not score
//    it);
//  - the spine-only cut with the head held: Newton-Euler on everything
//    above T1, less the halo's hold on the head and the muscles' pull, must
//    be the C7-T1 element's force (an independent path: the element law
//    from its own deformation). Without taking the halo out the two differ
//    by the hold, hundreds of newtons here. The head stays where the halo
//    holds it.
// Project headers first: glibc <signal.h> defines the macro si_value.
#include "io/csv.h"
#include "io/spec_io.h"
#include "model/builder.h"
#include "pipeline/run_case.h"

#include "common/case_copy.h"
#include "common/make_channel.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace neckval {
namespace {

const std::string kCase = std::string(NECKVAL_SOURCE_DIR) + "/cases/kang2018-twist";

using testing::makeChannel;

TEST(KangTwist, TurnAxisIsTheRestNeckLine) {
    const CaseSpec cs = loadCase(kCase);
    const ModelSpec spec = cs.modelFor(cs.default_variant);
    SimbodyModel model(spec, loadDrive(cs));
    const SimTK::MultibodySystem& sys = model.getSystem();
    SimTK::State s = sys.getDefaultState();
    sys.realize(s, SimTK::Stage::Position);
    const auto& matter = sys.getMatterSubsystem();
    SimTK::Vec3 t1(0), head(0);
    // The model's bodies in order, past the massless links of the base's drive chain.
    size_t next = 0;
    for (SimTK::MobilizedBodyIndex i(1); i < matter.getNumBodies() && next < spec.bodies.size(); ++i) {
        const SimTK::MobilizedBody& mb = matter.getMobilizedBody(i);
        if (mb.getBodyMass(s) == 0) continue;
        const std::string& name = spec.bodies.at(next++).name;
        if (name == "T1") t1 = mb.getBodyOriginLocation(s);
        if (name == "head") head = mb.getBodyOriginLocation(s);
    }
    ASSERT_EQ(next, spec.bodies.size());
    const SimTK::Vec3 line = (head - t1).normalize();
    const std::vector<double>& axis = spec.params.at("T2.rotation_axis").value;
    std::printf("rest neck line T1 -> head origin: [%.5f, %.5f, %.5f], %.2f cm long, %.2f deg from vertical\n",
                line[0], line[1], line[2], (head - t1).norm() * 100, std::acos(line[2]) * 180 / M_PI);
    // 1e-4: the case writes the axis to 5 decimals (1e-4 rad = 0.006 deg).
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(axis.at(static_cast<size_t>(k)), line[k], 1e-4) << k;
}

TEST(KangTwist, DriveReproducesTheDigitisedRotation) {
    const CaseSpec cs = loadCase(kCase);
    const VariantResult vr = runVariant(cs, nullptr, "passive", {}, nullptr);
    ASSERT_TRUE(vr.ok) << vr.failure;
    const CsvTable ref = readCsv(kCase + "/reference/mean.csv");
    const std::vector<double> t = ref.time();
    const std::vector<double>& rot = ref.column("base_rot_z").values;  // rad (converted at load)
    const auto& model = vr.series.get("base_rot_z");
    double worst = 0, t_worst = 0;
    for (size_t i = 0; i < t.size(); ++i) {
        const size_t k = static_cast<size_t>(std::lround(t[i] / 1e-4));
        if (k >= model.values.size()) break;
        if (std::abs(model.values[k] - rot[i]) > worst) {
            worst = std::abs(model.values[k] - rot[i]);
            t_worst = t[i];
        }
    }
    std::printf("drive vs digitised rotation: worst %.2f deg at %.1f ms\n", worst * 180 / M_PI, t_worst * 1e3);
    // 3 deg: the drive is SAFER's curve 1510, not the measured trace, and the
    // rotation is digitised from a figure (26 points over 220 ms); measured
    // 2.70 deg at 53 ms, on the steepest part (1.8 deg/ms).
    EXPECT_LT(worst, 3.0 * M_PI / 180);
    // The peak turn, 87.0 deg at 80-100 ms, against the data's 87.6 deg.
    double peak = 0;
    for (double v : model.values) peak = std::max(peak, v);
    EXPECT_NEAR(peak * 180 / M_PI, 87.6, 1.0);
}

TEST(KangTwist, SpineCutLeavesTheHaloOut) {
    const CaseSpec cs = loadCase(kCase);
    SimbodyModel model(cs.modelFor(cs.default_variant), loadDrive(cs));
    const SimTK::MultibodySystem& sys = model.getSystem();
    SimTK::State s0 = model.makeInitialState();
    SimTK::RungeKuttaMersonIntegrator integ(sys);
    integ.setAccuracy(1e-8);
    integ.setConstraintTolerance(1e-10);
    integ.initialize(s0);
    const double t_check = 0.06;  // s: mid-turn, 74 deg
    while (integ.getTime() < t_check - 1e-12) integ.stepTo(t_check);
    const SimTK::State& s = integ.getState();
    sys.realize(s, SimTK::Stage::Acceleration);
    // The head stays where the halo holds it (constraint tolerance 1e-10).
    const ChannelSpec headMoved = makeChannel("displacement_lab", "head", "", "resultant");
    EXPECT_LT(model.calcChannel(s, headMoved), 1e-6);  // m
    ChannelSpec cell = makeChannel("section_force", "T1", "", "x");
    SimTK::Vec3 spine, all, element;
    for (int k = 0; k < 3; ++k) {
        cell.component = std::string(1, "xyz"[k]);
        cell.cut = "above_body_spine";
        spine[k] = model.calcChannel(s, cell);
        cell.cut = "above_body";
        all[k] = model.calcChannel(s, cell);
        element[k] = model.calcChannel(s, makeChannel("element6_force", "", "C7T1", cell.component));
    }
    std::printf("at 60 ms: spine cut |F| %.6f N, C7-T1 element |F| %.6f N, halo and muscles %.1f N\n", spine.norm(),
                element.norm(), (all - spine).norm());
    EXPECT_GT(element.norm(), 10.0);  // N: the twist loads the element
    // 1e-5 N on ~250 N: exact at one state up to the constraint's
    // projection tolerance.
    EXPECT_NEAR(spine.norm(), element.norm(), 1e-5);
    EXPECT_GT((all - spine).norm(), 10.0);  // N: the halo carries load (the check is not vacuous)
    // A zeroed spine cut with a held body has no settled start: refused.
    cell.measure = "zeroed";
    cell.cut = "above_body_spine";
    EXPECT_THROW(model.calcChannel(s, cell), std::invalid_argument);
}

// The same refusal at load, naming the file, the channel and the field: a
// copy of the case (with the model and parameter files it points to) whose
// torsion channel asks to be zeroed.
TEST(KangTwist, ZeroedSpineCutWithAHeldHeadIsRefusedAtLoad) {
    const testing::CaseCopy copy("kang2018-twist", "twist_zeroed");
    const std::filesystem::path toml = copy.toml();
    std::string text = copy.readToml();
    const std::string from = "component = \"z\"\nmeasure = \"total\"\ncut = \"above_body_spine\"";
    const size_t pos = text.find(from);
    ASSERT_NE(pos, std::string::npos);
    text.replace(pos, from.size(), "component = \"z\"\nmeasure = \"zeroed\"\ncut = \"above_body_spine\"");
    copy.writeToml(text);
    std::string message;
    try {
        loadCase(copy.dir().string());
    } catch (const std::exception& e) {
        message = e.what();
    }
    EXPECT_NE(message.find(toml.string()), std::string::npos) << message;
    EXPECT_NE(message.find("channel[0].measure: zeroed with [input.held] body 'head'"), std::string::npos) << message;
}

// A whole-interface cut whose section holds the held head would read the
// halo's reaction as load through the cut: refused at load, naming the
// spine-only cut to use. above_body T1 holds the head (T1's descendant);
// above_body head does not (the cut body itself is outside an above cut),
// so that one loads.
TEST(KangTwist, WholeInterfaceCutHoldingTheHeldHeadIsRefusedAtLoad) {
    const testing::CaseCopy copy("kang2018-twist", "twist_whole_cut");
    const std::filesystem::path toml = copy.toml();
    std::string text = copy.readToml();
    const std::string from = "cut = \"above_body_spine\"";
    const size_t pos = text.find(from);
    ASSERT_NE(pos, std::string::npos);
    auto load = [&](const std::string& cut_text) {
        std::string t = text;
        t.replace(t.find(from), from.size(), cut_text);
        copy.writeToml(t);
        try {
            loadCase(copy.dir().string());
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string message = load("cut = \"above_body\"");
    EXPECT_NE(message.find(toml.string()), std::string::npos) << message;
    EXPECT_NE(message.find("channel[0].cut: 'above_body' of body 'T1' holds the [input.held] body 'head'"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("expected above_body_spine"), std::string::npos) << message;
    // The same cut on the held body itself leaves it outside the section.
    const std::string on_head = text.substr(0, text.rfind("body = \"T1\"", pos)) + "body = \"head\"" +
                                text.substr(text.rfind("body = \"T1\"", pos) + 11);
    text = on_head;
    EXPECT_EQ(load("cut = \"above_body\""), "");
}

}  // namespace
}  // namespace neckval
