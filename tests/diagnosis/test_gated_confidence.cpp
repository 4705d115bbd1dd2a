// A verdict's confidence means what it says when a gate, not the evidence,
// decided it (issue 15 part 4). The draw: bench/truth_bench's VDT L7 draw 1
// of seed 19 with lab noise (tests/common/truth/vdt_truth.h, hand-derived
// torso-neck-head equations by their own RK4: a damping ramp on the slip's
// damper, factor 2.06 from 128 ms, changing head_accel_z's RMS by 7.6 %),
// made here the way runVdtTrial makes it and diagnosed blind on the default
// viscoelastic variant as the bench does (quick budget, about 6 s). Before
// the fix the verdict was `recalibrate` at confidence 1.000 while the ramp
// held a BIC weight of 0.43 to the recalibration's 0.32: every effect there
// adds less than the 2 % floor to the recalibrated curves, and the floor's
// candidates had their weights added to the verdict's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "diagnose/diagnose.h"
#include "io/spec_io.h"
#include "truth/measure.h"
#include "truth/trial.h"
#include "truth/vdt_b9_truth.h"
#include "truth/vdt_truth.h"

namespace neckval::truth {
namespace {

TEST(GatedConfidence, ARampTheGatesSetAsideKeepsItsWeightAgainstRecalibrate) {
    const CaseSpec cs0 = asVdtL7Diagnosed(loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/vdt-10gz-l7"));
    const ModelSpec model = cs0.modelFor(cs0.default_variant);
    const VdtPulse pulse = loadVdtPulse(cs0);
    const int every = static_cast<int>(std::lround(cs0.sim.output_dt / 1e-5));
    const VdtTrace nominal = solveVdt(model, pulse, {"none", "none", "none", {}, ""}, 1e-5, cs0.sim.t_end, every);
    std::seed_seq seq{19ul, 1ul, 15ul, 7ul};  // runVdtTrial's generator for (seed 19, draw 1)
    std::mt19937_64 g(seq);
    const VdtDraw d = drawVdt(model, pulse, "damping_ramp", g, nominal);
    const NoiseModel noise = drawNoise("lab", g);
    const Reference ref = measure(d.clean.t, {{"head_accel_z", d.clean.az}}, noise, g);
    // The truth is an in-catalog effect of the size the issue requires found.
    ASSERT_GE(d.rms_change, 0.05);
    CaseSpec cs = cs0;
    cs.scoring.cfc = noise.cfc;  // the diagnosis is told the record's filter, as diagnoseBlind tells it
    DiagnoseOptions o;
    o.jobs = 1;
    o.quick = true;
    o.windows = 0;
    std::vector<std::string> said;  // the recalibration, the longest step, reports its search
    o.progress = [&](const std::string& m) { said.push_back(m); };
    const DiagnosisResult r = diagnose(cs, cs.default_variant, ref.t, ref.channels, "truth", o);
    EXPECT_TRUE(std::any_of(said.begin(), said.end(),
                            [](const std::string& m) { return m.rfind("  recalibration ", 0) == 0 && m.find(" simulations, best objective ") != std::string::npos; }));
    std::printf("damping_ramp factor %.2f from %.0f ms (RMS change %.1f %%) -> %s at %.3f, decided by %s against %s (%.3f)\n",
                d.mechanism.param("factor"), d.mechanism.param("t0"), 100 * d.rms_change, r.verdict.c_str(), r.confidence,
                r.decided_by.c_str(), r.set_aside.c_str(), r.set_aside_weight);

    // The BIC weights of the fitted candidates (they sum to 1).
    const ModelCandidate* top = nullptr;
    double verdictWeight = 0, sum = 0;
    const std::string verdictModel = r.verdict == "none" ? "nominal" : r.verdict;
    for (const auto& c : r.candidates) {
        sum += c.weight;
        if (!top || c.weight > top->weight) top = &c;
        if (c.id == verdictModel) verdictWeight = c.weight;
    }
    ASSERT_NEAR(sum, 1, 1e-9);
    ASSERT_NE(top, nullptr);
    if (r.verdict == "damping_ramp") {
        std::printf("  the ramp is named (right): no gate decided against it here\n");
        return;
    }
    // The premise of this test: a gate set aside the candidate with the
    // largest weight (0.43, the ramp, at the time of writing). If a better
    // diagnosis names the ramp, the early return above passes; a verdict
    // that is neither must still have been decided against that candidate.
    ASSERT_NE(top->id, verdictModel) << "the verdict's model holds the largest weight: no gate decided";
    EXPECT_EQ(r.set_aside, top->id);
    EXPECT_DOUBLE_EQ(r.set_aside_weight, top->weight);
    // One of decideVerdict's gates (the held-out check carries its own
    // predictive weight instead: confidence.h).
    ASSERT_TRUE(r.decided_by == "threshold" || r.decided_by == "min_change") << r.decided_by;
    // The bounds, and why: a model's BIC weight is its approximate posterior
    // probability among the candidates; a rule that rejects a rival does not
    // move that rival's probability to the verdict. So the verdict's
    // confidence is its own model's weight, at most 1 - the rival's weight,
    // and since the rival holds more than the verdict's own model, below one
    // half: a wrong verdict (the truth is a ramp) must not land in the
    // reliability table's >= 0.95 bin, nor above 0.5.
    EXPECT_DOUBLE_EQ(r.confidence, verdictWeight);
    EXPECT_LE(r.confidence, 1 - top->weight + 1e-12);
    EXPECT_LT(r.confidence, 0.5);
    // The JSON says which gate decided and what it set aside.
    const auto j = toJson(r, cs);
    EXPECT_EQ(j["verdict"]["decided_by"], r.decided_by);
    EXPECT_EQ(j["verdict"]["set_aside"], top->id);
}

// A name the catalog's weights carry but its own residuals do not
// (checkNamedResiduals): bench/truth_bench's VDT B9 draw 23 of seed 26,
// digitised (tests/common/truth/vdt_b9_truth.h: Lagrange's equations by
// hand; dry friction on the slip, 14.6 N, tanh below 5 mm/s, changing the
// compared RMS by 5.6 %; out of the catalog), diagnosed blind on table_4_2
// as the bench does (quick budget, about 20 s). Before the check it read
// rotational_quadratic_damping at 0.960 (BIC 0.960, held out 1.000), its
// own residual on head_accel_x 5.1 % structured: a confident wrong name.
TEST(GatedConfidence, DryFrictionAbsorbedByAnEffectIsNotNamedConfidently) {
    const CaseSpec b9 = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/vdt-10gz-b9");
    TrialRequest rq;
    rq.seed = 26;
    rq.index = 23;
    rq.mechanism = "coulomb_friction";
    rq.noise = "digitised";
    const TrialOutcome o = runVdtB9Trial(b9, rq);
    std::printf("%s -> %s at %.3f (%s)\n", o.truth.dump().c_str(), o.verdict.c_str(), o.confidence, o.right ? "right" : "wrong");
    ASSERT_EQ(o.kind, "out_of_catalog");
    ASSERT_GE(o.rms_change, 0.05) << "the issue's size";
    // The rule for a mechanism the catalog lacks: unexplained, or
    // nothing named above 0.5; and never a wrong name at >= 0.95.
    EXPECT_TRUE(o.right) << o.verdict << " at " << o.confidence;
    EXPECT_FALSE(o.wrong_confident);
    if (o.named) {
        EXPECT_LE(o.confidence, kStructuredNameCap);
    }
}

}  // namespace
}  // namespace neckval::truth
