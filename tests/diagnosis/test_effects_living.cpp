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
#include <tuple>
#include <vector>

#include "common/case_copy.h"
#include "common/double_integral.h"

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

// shear_compliance on the NBDL model, read back from the built model: one
// motion segment slid along its own x by +/-1 mm, nothing else. factor 0.3.
// By hand (seed 002's K, models/dejager-10body.toml): the element's force
// along x is A factor k11 t_x, k11_pos = 140e3 N/m for t_x >= 0, k11_neg =
// 50e3 N/m for t_x < 0; the couplings are not shear stiffness and keep
// their values: force z A k13 t_x (k13 = 8e3 N/m), moment y A k15 t_x (k15 =
// -800 N/rad). C7-T1 (A 1.98) and C0-C1 (A 3.11): every level.
TEST(EffectsLiving, ShearComplianceScalesTheShearStiffnessOfEveryElementOnly) {
    const CaseSpec cs = frontal();
    const ModelSpec base = cs.modelFor("baseline");
    std::string why;
    const auto p = findEffectParams("shear_compliance", cs, base, &why);
    ASSERT_EQ(p.size(), 1u);
    EXPECT_EQ(why, "");
    const EffectedModel e = applyEffect("shear_compliance", {0.3}, cs, base);
    SimbodyModel model(e.model, loadDrive(cs));
    const SimTK::MultibodySystem& sys = model.getSystem();
    const auto& matter = sys.getMatterSubsystem();
    const std::vector<std::tuple<std::string, int, double>> levels = {{"C7T1", 3, 1.98}, {"C0C1", 10, 3.11}};
    for (const auto& [joint, mbx, A] : levels)
        for (const double tx : {1e-3, -1e-3}) {
            SCOPED_TRACE(joint + " t_x " + std::to_string(tx));
            SimTK::State s = sys.getDefaultState();
            matter.getMobilizedBody(SimTK::MobilizedBodyIndex(mbx)).setOneQ(s, 5, tx);  // Bushing q5 = t_x
            sys.realize(s, SimTK::Stage::Velocity);
            const double k11 = tx > 0 ? 140e3 : 50e3;
            // 1e-9 N (N m): products of exact numbers; the factor 0.3 shows
            // as 70 % of the seed's force, 97 N at C7-T1, 305 N at C0-C1 (+1 mm).
            EXPECT_NEAR(model.calcChannel(s, channel("element6_force", joint, "x")), A * 0.3 * k11 * tx, 1e-9);
            EXPECT_NEAR(model.calcChannel(s, channel("element6_force", joint, "z")), A * 8e3 * tx, 1e-9);
            EXPECT_NEAR(model.calcChannel(s, channel("element6_moment", joint, "y")), A * -800 * tx, 1e-9);
        }
    // The other rows untouched, the origin says why the shear changed.
    for (const auto& j : base.elements6) {
        EXPECT_EQ(e.model.params.at(j + ".k33_pos").scalar(), base.params.at(j + ".k33_pos").scalar()) << j;
        EXPECT_EQ(e.model.params.at(j + ".d11").scalar(), base.params.at(j + ".d11").scalar()) << j;
        EXPECT_EQ(e.model.params.at(j + ".k11_neg").origin.source, "effect shear_compliance") << j;
    }
    // Not on a model without 6x6 elements (BioSID's planar pendulum).
    const CaseSpec bio = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/biosid-lateral-hnp");
    findEffectParams("shear_compliance", bio, bio.modelFor(bio.default_variant), &why);
    EXPECT_EQ(why, "the model has no 6x6 elements");
}

// Seed 002 Table 2's level factor A of the element on body index b (3 =
// C7 .. 10 = head, models/dejager-10body.toml's order).
double e6A(int b) {
    static const double A[] = {1.98, 1.84, 1.51, 1.27, 1.38, 1.0, 2.31, 3.11};
    return A[b - 3];
}

// Positive definite by Cholesky (a symmetric n x n block at (u0, u0)).
bool isPositiveDefinite(const SimTK::Matrix& K, int u0, int n) {
    std::vector<double> L(static_cast<size_t>(n * n), 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) {
            double sum = K(u0 + i, u0 + j);
            for (int k = 0; k < j; ++k) sum -= L[static_cast<size_t>(i * n + k)] * L[static_cast<size_t>(j * n + k)];
            if (i == j) {
                if (sum <= 0) return false;
                L[static_cast<size_t>(i * n + i)] = std::sqrt(sum);
            } else {
                L[static_cast<size_t>(i * n + j)] = sum / L[static_cast<size_t>(j * n + j)];
            }
        }
    return true;
}

// The effect's lower bound is a physical one: at it every element's
// stiffness (the built model's tangent K, on the softest branch: t_x < 0,
// t_z >= 0, phi_y >= 0) stays positive definite; at 0.05 the sagittal
// block (k11_neg factor, k13, k15, k33_pos, k35, k55_pos) is not (by hand
// from its leading minors: positive only above factor 0.086), and the
// builder refuses the model (a neck that slides without resistance).
TEST(EffectsLiving, ShearComplianceLowerBoundKeepsEveryElementPositiveDefinite) {
    const CaseSpec cs = frontal();
    const ModelSpec base = cs.modelFor("baseline");
    const double lo = findEffectParams("shear_compliance", cs, base, nullptr).at(0).lo;
    EXPECT_GE(lo, 0.086);
    SimbodyModel model(applyEffect("shear_compliance", {lo}, cs, base).model, loadDrive(cs));
    const SimTK::MultibodySystem& sys = model.getSystem();
    const auto& matter = sys.getMatterSubsystem();
    SimTK::State s = sys.getDefaultState();
    for (int b = 3; b <= 10; ++b) {  // C7 .. head: the eight Bushings (q0 phi_y, q4 t_z, q5 t_x)
        const auto& mb = matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b));
        mb.setOneQ(s, 0, 1e-3);
        mb.setOneQ(s, 4, 1e-4);
        mb.setOneQ(s, 5, -1e-4);
    }
    sys.realize(s, SimTK::Stage::Velocity);
    SimTK::Matrix K, D;
    model.calcElementStiffnessDamping(s, K, D);
    for (int b = 3; b <= 10; ++b) {
        const int u0 = matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b)).getFirstUIndex(s);
        EXPECT_TRUE(isPositiveDefinite(K, u0, 6)) << "body " << b;
        // The shear row is the scaled one: A lo k11_neg on this branch.
        EXPECT_NEAR(K(u0 + 5, u0 + 5), e6A(b) * lo * 50e3, 1e-6) << "body " << b;
    }
    try {
        SimbodyModel soft(applyEffect("shear_compliance", {0.05}, cs, base).model, loadDrive(cs));
        ADD_FAILURE() << "factor 0.05 built a model whose elements are not positive definite";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
    }
}

// t1_motion (issue 14 part 5): the case's measured T1 z translation and
// rotation ([[input.extra]], variant t1_motion) added to the x slide of the
// baseline. Read back from the built model with the base prescribed at
// time t (the neck's response does not enter): T1's origin (the pivot)
// moves along lab z by the exact double integral of the z table and T1
// turns by that of the angular table, about lab y. 1e-9 m and 1e-9 rad:
// the drive integrates the tables exactly (tests/model/test_base_motion);
// at 80, 120, 160 ms the mean T1 z is -1.1, 8.3, 12.3 mm and its rotation
// 1.8, 15.1, 20.8 deg (the double integrals, computed here), far above. The effect's tables are the
// variant's (same parameter tables), and it does not apply twice.
TEST(EffectsLiving, T1MotionAddsTheMeasuredZAndPitchToTheSlide) {
    const CaseSpec cs = frontal();
    const ModelSpec base = cs.modelFor("baseline");
    std::string why;
    EXPECT_TRUE(findEffectParams("t1_motion", cs, base, &why).empty());  // a switch
    ASSERT_EQ(why, "");
    const EffectedModel e = applyEffect("t1_motion", {}, cs, base);
    const ModelSpec variant = cs.modelFor("t1_motion");
    for (const char* p : {"T2.translation2_accel", "T2.rotation_accel_y"}) {
        ASSERT_TRUE(e.model.params.count(p)) << p;
        EXPECT_EQ(e.model.params.at(p).of_time->values, variant.params.at(p).of_time->values) << p;
        EXPECT_EQ(e.model.params.at(p).of_time->times, variant.params.at(p).of_time->times) << p;
    }
    EXPECT_EQ(e.model.params.at("T2.rotation_pivot").value, variant.params.at("T2.rotation_pivot").value);
    findEffectParams("t1_motion", cs, variant, &why);
    EXPECT_EQ(why, "the variant already drives the base beyond the x slide");

    const InputExtraSpec *z = nullptr, *pitch = nullptr;
    for (const auto& x : cs.input.extra) (x.motion == "translation" ? z : pitch) = &x;
    ASSERT_TRUE(z && pitch);
    SimbodyModel model(e.model, loadDrive(cs));
    const SimTK::MultibodySystem& sys = model.getSystem();
    ChannelSpec oz = channel("displacement_lab", "", "z");
    oz.body = "T1";
    oz.point = "origin";
    ChannelSpec turn = channel("rotation_bryant", "", "y"), tilt = channel("rotation_bryant", "", "x");
    turn.body = tilt.body = "T1";
    for (const double t : {0.08, 0.12, 0.16}) {
        SimTK::State s = model.makeInitialState();
        s.setTime(t);
        sys.realize(s, SimTK::Stage::Time);
        sys.prescribe(s);
        sys.realize(s, SimTK::Stage::Position);
        const double Z = testing::calcDoubleIntegral(z->t, z->accel, t), th = testing::calcDoubleIntegral(pitch->t, pitch->accel, t);
        EXPECT_NEAR(model.calcChannel(s, oz), Z, 1e-9) << "t = " << t;
        EXPECT_NEAR(model.calcChannel(s, turn), th, 1e-9) << "t = " << t;  // T1's turn from rest about lab y
        EXPECT_NEAR(model.calcChannel(s, tilt), 0.0, 1e-12) << "a pitch about y only";
    }
}

}  // namespace
}  // namespace neckval
