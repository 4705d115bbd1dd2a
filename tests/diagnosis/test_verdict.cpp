// decideVerdict (diagnose() step 5) on hand-made candidates: the BIC
// threshold and the floor on what an effect adds to the recalibrated curves.
// No simulation: each candidate carries the scores step 4 would have given.
#include <gtest/gtest.h>

#include <cmath>

#include "diagnose/diagnose.h"

namespace neckval {
namespace {

ModelCandidate candidate(const std::string& id, double d_bic, double change) {
    ModelCandidate c;
    c.id = id;
    c.title = id;
    c.cause = "test";
    c.fit.best.ok = true;
    c.d_bic = d_bic;
    c.bic = -2000 + d_bic;  // recalibrate at -2000
    c.d_aicc = d_bic;
    c.change_vs_recalibrate = change;
    c.weight = std::exp(-d_bic / 2);  // unnormalised: the verdict only adds them
    return c;
}

struct Scored {
    ModelCandidate nom = candidate("nominal", 1300, 0.28), rec = candidate("recalibrate", 0, 0);
    DiagnosisResult R;
    Scored() {
        R.threshold = 10;
        R.min_change = 0.02;
    }
};

// The failing truth draw (BioSID seed 94718: a pure rescaling, stiffness
// x 1.48, damping x 0.91): stiffness_decay gained 13.4 in BIC by adding
// 0.8 % of RMS. It must come out recalibrate, and the text must say why.
TEST(Verdict, AnEffectBelowTheFloorIsNotNamedWhateverItsBic) {
    Scored s;
    const std::vector<ModelCandidate> eff = {candidate("stiffness_decay", -13.4, 0.0082), candidate("time_offset", 5.5, 0.0003)};
    const auto ranked = decideVerdict(s.nom, s.rec, eff, s.R);
    EXPECT_EQ(s.R.verdict, "recalibrate");
    EXPECT_EQ(s.R.below_floor, "stiffness_decay");
    EXPECT_NE(s.R.verdict_text.find("stiffness_decay passes the threshold but adds 0.8 %"), std::string::npos) << s.R.verdict_text;
    for (const auto* c : ranked) EXPECT_NE(c->id, "stiffness_decay");
    // Its BIC weight counts for the recalibration it barely changes.
    EXPECT_DOUBLE_EQ(s.R.confidence, s.rec.weight + eff[0].weight + eff[1].weight);
}

// The same gain with a change above the floor is named (the smallest named
// effect in the hidden-effect tests added 6 %).
TEST(Verdict, AnEffectAboveTheFloorAndTheThresholdIsNamed) {
    Scored s;
    const std::vector<ModelCandidate> eff = {candidate("stiffness_decay", -13.4, 0.06), candidate("time_offset", 5.5, 0.0003)};
    decideVerdict(s.nom, s.rec, eff, s.R);
    EXPECT_EQ(s.R.verdict, "stiffness_decay");
    EXPECT_TRUE(s.R.below_floor.empty());
}

// Below the floor, the next effect that clears both is named; and a floor of
// 0 restores the BIC-only rule.
TEST(Verdict, TheNextEffectClearingBothIsNamedAndAZeroFloorIsBicOnly) {
    Scored s;
    const std::vector<ModelCandidate> eff = {candidate("stiffness_decay", -40, 0.005), candidate("hysteresis", -25, 0.05)};
    decideVerdict(s.nom, s.rec, eff, s.R);
    EXPECT_EQ(s.R.verdict, "hysteresis");
    EXPECT_EQ(s.R.below_floor, "stiffness_decay");
    Scored z;
    z.R.min_change = 0;
    decideVerdict(z.nom, z.rec, eff, z.R);
    EXPECT_EQ(z.R.verdict, "stiffness_decay");
}

}  // namespace
}  // namespace neckval
