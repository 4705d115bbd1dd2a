// The living-neck effects' model edits on physics (diagnose/effects_living.h),
// on seed 002's 10-body model of the NBDL 15 g case.
// Project headers first (glibc's si_value macro, see tests/sim/test_biosid_energy.cpp).
#include "diagnose/effects.h"
#include "diagnose/effects_living.h"
#include "io/spec_io.h"
#include "model/builder.h"
#include "model/drive.h"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "common/case_copy.h"

namespace neckval {
namespace {

CaseSpec frontal() { return loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/nbdl-frontal-15g"); }

ChannelSpec channel(const std::string& q, const std::string& joint, const std::string& comp) {
    ChannelSpec c;
    c.name = q;
    c.quantity = q;
    c.joint = joint;
    c.component = comp;
    return c;
}

// The effect applied to the NBDL model, after checking that it applies
// with three parameters.
EffectedModel applied(const std::string& effect, const std::vector<double>& v) {
    const CaseSpec cs = frontal();
    const ModelSpec base = cs.modelFor("baseline");
    std::string why;
    EXPECT_EQ(findEffectParams(effect, cs, base, &why).size(), 3u);
    EXPECT_EQ(why, "");
    return applyEffect(effect, v, cs, base);
}

// C0-C1 flexed by 0.3 rad, nothing else. factor 0.4, width 10 deg, k_end
// 200 N m/rad^2. By hand: the element's moment A factor k55_pos phi =
// 3.11 * 0.4 * 151.8 * 0.3 = 56.654 N m; the neutral_zone law's (nz_k 0)
// 200 (0.3 - 0.174533)^2 = 3.1484 N m, resisting flexion (joint_moment > 0).
TEST(EffectsLiving, UpperJointNonlinearSoftensTheElementAndStiffensBeyondTheZone) {
    const CaseSpec cs = frontal();
    const EffectedModel e = applied("upper_joint_nonlinear", {0.4, 10.0, 200.0});
    SimbodyModel model(e.model, loadDrive(cs));
    const SimTK::MultibodySystem& sys = model.getSystem();
    SimTK::State s = model.makeInitialState();
    sys.getMatterSubsystem().getMobilizedBody(SimTK::MobilizedBodyIndex(10)).setOneQ(s, 0, 0.3);  // phi_y
    sys.realize(s, SimTK::Stage::Velocity);
    // 1e-9 N m: products of exact numbers.
    EXPECT_NEAR(model.calcChannel(s, channel("element6_moment", "C0C1", "y")), 3.11 * 0.4 * 151.8 * 0.3, 1e-9);
    const double excess = 0.3 - 10 * M_PI / 180;
    EXPECT_NEAR(model.calcChannel(s, channel("joint_moment", "C0C1", "")), 200 * excess * excess, 1e-9);
    EXPECT_NEAR(model.calcChannel(s, channel("joint_angle", "C0C1", "")), 0.3, 1e-15);
    // Applied twice (a pair with itself) would stack two laws: refused.
    std::string why;
    findEffectParams("upper_joint_nonlinear", cs, e.model, &why);
    EXPECT_NE(why, "");
}

// The Kang side case (bending_axis = "x"): C0C1 bent laterally by 0.3 rad
// (phi_x, Bushing q2), nothing else. factor 0.5, width 5 deg, k_end 1e4
// N m/rad^2 per unit A. By hand: the element's moment about x A factor k44
// phi_x = 3.11 * 0.5 * 171.9 * 0.3 = 80.19 N m (no other coordinate moves,
// so no coupling adds); the neutral_zone law's 3.11 * 1e4 (0.3 - 0.087266)^2
// = 1407.6 N m, resisting the bend. Flexion keeps its stiffness.
TEST(EffectsLiving, SegmentEndStiffeningActsOnTheCasesBendingAxisAtEveryLevel) {
    const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/kang2018-side");
    const ModelSpec base = cs.modelFor(cs.default_variant);
    std::string why;
    ASSERT_EQ(findEffectParams("segment_end_stiffening", cs, base, &why).size(), 3u) << why;
    const EffectedModel e = applyEffect("segment_end_stiffening", {0.5, 5.0, 1e4}, cs, base);
    int laws = 0;
    for (const auto& l : e.model.laws) laws += l.type == "neutral_zone" && l.coordinate == "rotation_x";
    EXPECT_EQ(laws, 8);  // every level
    EXPECT_EQ(e.model.params.at("C7T1.nz_k_end").scalar(), 1.98 * 1e4);
    EXPECT_EQ(e.model.params.at("C7T1.k55_pos").scalar(), base.params.at("C7T1.k55_pos").scalar());
    SimbodyModel model(e.model, loadDrive(cs));
    const SimTK::MultibodySystem& sys = model.getSystem();
    SimTK::State s = sys.getDefaultState();                                                       // the nominal pose (the case's equilibrium start aside)
    sys.getMatterSubsystem().getMobilizedBody(SimTK::MobilizedBodyIndex(10)).setOneQ(s, 2, 0.3);  // C0C1 phi_x
    sys.realize(s, SimTK::Stage::Velocity);
    // 1e-9 N m: products of exact numbers.
    EXPECT_NEAR(model.calcChannel(s, channel("element6_moment", "C0C1", "x")), 3.11 * 0.5 * 171.9 * 0.3, 1e-9);
    const double excess = 0.3 - 5 * M_PI / 180;
    EXPECT_NEAR(model.calcChannel(s, channel("joint_moment", "C0C1", "")), 3.11 * 1e4 * excess * excess, 1e-9);
    // Without a bending axis the effect does not apply (the NBDL cases state none).
    findEffectParams("segment_end_stiffening", frontal(), frontal().modelFor("baseline"), &why);
    EXPECT_EQ(why, "no [diagnosis] bending_axis");
}

// The same mechanism written as data: a variant of a copy of the Kang side
// case whose [[variant.NAME.add_law]] tables and set give each level's k44
// times 0.5 and a neutral_zone on phi_x (zone 5 deg, k_end 1e4 A_j). The
// case file's path (spec_io, CaseSpec::modelFor) must build the model the
// effect's code builds: the same laws on the same coordinates and the same
// parameter values (to 1e-9 relative: the decimal values of the TOML text).
TEST(EffectsLiving, SegmentEndStiffeningWrittenAsVariantLawsIsTheSameModel) {
    const testing::CaseCopy copy("kang2018-side", "add_law");
    const std::vector<std::pair<std::string, double>> levels = {{"C7T1", 1.98}, {"C6C7", 1.84}, {"C5C6", 1.51}, {"C4C5", 1.27}, {"C3C4", 1.38}, {"C2C3", 1.0}, {"C1C2", 2.31}, {"C0C1", 3.11}};
    std::ostringstream v;
    v << "\n[variant.stiff_as_data]\ndescription = \"test\"\n[variant.stiff_as_data.set]\n";
    const std::string o = "kind = \"assumed\", source = \"test\"";
    for (const auto& [j, a] : levels) v << "\"" << j << ".k44\" = { value = " << 0.5 * 171.9 << ", unit = \"N m/rad\", " << o << " }\n";
    for (const auto& [j, a] : levels)
        v << "[[variant.stiff_as_data.add_law]]\njoint = \"" << j << "\"\ntype = \"neutral_zone\"\ncoordinate = \"rotation_x\"\n"
          << "nz_k = { value = 0, unit = \"N m/rad\", " << o << " }\nnz_width = { value = 5, unit = \"deg\", " << o << " }\n"
          << "nz_k_end = { value = " << 1e4 * a << ", unit = \"N m/rad^2\", " << o << " }\nnz_c = { value = 0, unit = \"N m s/rad\", " << o << " }\n";
    // The variant goes before the case's first [[xy_plot]] (a TOML array of
    // tables after it would belong to the last table opened).
    const std::filesystem::path file = copy.dir() / "case.toml";
    std::ifstream in(file);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    text.insert(text.find("\n[[xy_plot]]"), v.str());
    std::ofstream(file) << text;
    const CaseSpec cs = loadCase(copy.dir().string());

    ModelSpec byEffect = cs.modelFor("passive");
    applySegmentStiffening(byEffect, "x", {0.5, 5.0, 1e4}, "test");
    const ModelSpec byData = cs.modelFor("stiff_as_data");
    ASSERT_EQ(byData.laws.size(), byEffect.laws.size());
    for (size_t i = 0; i < byData.laws.size(); ++i) {
        EXPECT_EQ(byData.laws[i].joint, byEffect.laws[i].joint);
        EXPECT_EQ(byData.laws[i].type, byEffect.laws[i].type);
        EXPECT_EQ(byData.laws[i].coordinate, byEffect.laws[i].coordinate);
    }
    // passive sets muscle.k, T2.axis and the equilibrium; the data variant
    // does not, so compare the parameters the stiffening concerns.
    for (const auto& [j, a] : levels)
        for (const char* k : {".k44", ".k55_pos", ".nz_k", ".nz_width", ".nz_k_end", ".nz_c"}) {
            const double x = byData.params.at(j + k).scalar(), y = byEffect.params.at(j + k).scalar();
            EXPECT_NEAR(x, y, 1e-9 * std::max(1.0, std::abs(y))) << j << k;
        }
}

TEST(EffectsLiving, ActiveMusclesSetsTheExcitation) {
    const EffectedModel e = applied("active_muscles", {0.1, 0.7, 40.0});
    EXPECT_EQ(e.model.params.at("muscle.active.enabled").scalar(), 1.0);
    EXPECT_EQ(e.model.params.at("muscle.active.bracing").scalar(), 0.1);
    EXPECT_EQ(e.model.params.at("muscle.active.reflex").scalar(), 0.7);
    EXPECT_NEAR(e.model.params.at("muscle.active.delay").scalar(), 0.040, 1e-15);  // ms -> s
    // Not on a model without muscles (BioSID's planar pendulum).
    const CaseSpec bio = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/biosid-lateral-hnp");
    std::string why;
    findEffectParams("active_muscles", bio, bio.modelFor(bio.default_variant), &why);
    EXPECT_EQ(why, "the model has no muscles");
}

}  // namespace
}  // namespace neckval
