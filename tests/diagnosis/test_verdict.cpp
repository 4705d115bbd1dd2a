// decideVerdict (diagnose() step 5) on hand-made candidates: the BIC
// threshold and the floor on what an effect adds to the recalibrated curves.
// No simulation: each candidate carries the scores step 4 would have given.
// checkUnexplained (after step 6a) on hand-made residuals: lab noise that
// fails Ljung-Box is noise, a misfit above the floor is structure.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "diagnose/diagnose.h"
#include "signal/cfc.h"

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
    // The floor, not the evidence, decided: the confidence is the
    // recalibration's own weight (stiffness_decay's exp(13.4 / 2) = 812 times
    // larger stays evidence against it), and the result says which gate.
    EXPECT_DOUBLE_EQ(s.R.confidence, s.rec.weight);
    EXPECT_EQ(s.R.decided_by, "min_change");
    EXPECT_EQ(s.R.set_aside, "stiffness_decay");
    EXPECT_DOUBLE_EQ(s.R.set_aside_weight, eff[0].weight);
}

// Issue 15's VDT L7 draw (seed 19, draw 1: a damping ramp, factor 2.06 from
// 128 ms, 7.6 % of RMS, lab noise), as its dumped diagnosis scored it: every
// effect below both the threshold and the floor, the ramp 0.6 BIC units
// ahead of the recalibration. The verdict stays `recalibrate` (nothing
// clears the threshold), but the confidence is the recalibration's BIC
// weight, 0.32 of 1 here, not 1.000: the five effects' weights were added to
// it. Normalised weights as step 4 gives them (the sum is 1).
TEST(Verdict, AGatedCandidateKeepsItsWeightAgainstTheVerdict) {
    Scored s;
    std::vector<ModelCandidate> eff = {candidate("damping_ramp", -0.61, 0.011), candidate("quadratic_damping", 2.28, 0.0056),
                                       candidate("stiffness_decay", 2.71, 0.0121), candidate("time_offset", 3.21, 0.0039)};
    double sum = s.nom.weight + s.rec.weight;
    for (const auto& c : eff) sum += c.weight;
    s.nom.weight /= sum;
    s.rec.weight /= sum;
    for (auto& c : eff) c.weight /= sum;
    decideVerdict(s.nom, s.rec, eff, s.R);
    EXPECT_EQ(s.R.verdict, "recalibrate");
    // exp(-0.61 / 2) = 0.74 of the ramp's weight: 1 / (1 + 1.36 + 0.32 + 0.26 + 0.20) = 0.32.
    EXPECT_NEAR(s.R.confidence, 0.32, 0.005);
    EXPECT_LT(s.R.confidence, 1 - s.R.set_aside_weight);  // the verdict cannot hold what a rival holds
    EXPECT_EQ(s.R.set_aside, "damping_ramp");
    EXPECT_NEAR(s.R.set_aside_weight, 0.43, 0.005);
    EXPECT_EQ(s.R.decided_by, "threshold");  // 0.6 < 10: the threshold decides before the floor does
    EXPECT_NE(s.R.verdict_text.find("damping_ramp holds more (0.43) but improves the BIC over recalibrate by 0.6 (threshold 10) "
                                    "and adds 1.1 % of the channels' RMS (floor 2 %)"),
              std::string::npos)
        << s.R.verdict_text;
}

// "none" is the nominal model's weight alone: a recalibration within the
// threshold (4 BIC units better, weight exp(2) = 7.4 times the nominal's)
// leaves the verdict "none" at 1 / 8.4 = 0.12, decided by the threshold.
TEST(Verdict, NoneIsTheNominalWeightAlone) {
    Scored s;
    s.nom = candidate("nominal", 4, 0.01);
    const std::vector<ModelCandidate> eff = {candidate("time_offset", 6, 0.001)};
    const double sum = s.nom.weight + s.rec.weight + eff[0].weight;
    decideVerdict(s.nom, s.rec, eff, s.R);
    EXPECT_EQ(s.R.verdict, "none");
    EXPECT_NEAR(s.R.confidence / sum, std::exp(-2.0) / (1 + std::exp(-2.0) + std::exp(-3.0)), 1e-12);
    EXPECT_EQ(s.R.decided_by, "threshold");
    EXPECT_EQ(s.R.set_aside, "recalibrate");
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

// BioSID's two compared channels on the fit grid (0.5 ms over 0-200 ms, as
// makeFitTarget makes it), with reference RMS values of their size:
// hp_rotation 20 deg, hn_moment 20 N m.
FitTarget biosidGrid() {
    FitTarget T;
    T.output_dt = 0.5e-3;
    for (int k = 0; k <= 400; ++k) T.t.push_back(k * T.output_dt);
    T.channels = {"hp_rotation", "hn_moment"};
    T.scale = {20 * M_PI / 180, 20.0};
    T.weight = {1, 1};
    return T;
}

// What a lab does to a record (tests/common/truth/measure.h, its "lab"
// model): AR(1) noise with correlation time corr and stationary sd snr
// below the RMS, a CFC filter, an offset and a linear drift (fractions of
// the RMS), made at the record's 0.1 ms and read on the fit grid.
std::vector<double> labNoise(const FitTarget& T, double scale, double snr_db, double corr, int cfc, double offset,
                             double drift, std::mt19937_64& g) {
    const double dt = 1e-4, sigma = scale * std::pow(10.0, -snr_db / 20), phi = std::exp(-dt / corr);
    std::normal_distribution<double> n01(0, 1);
    std::vector<double> x(2001);
    x[0] = sigma * n01(g);
    for (size_t k = 1; k < x.size(); ++k) x[k] = phi * x[k - 1] + sigma * std::sqrt(1 - phi * phi) * n01(g);
    x = filterCfc(x, dt, cfc);
    std::vector<double> r;
    for (size_t k = 0; k < T.t.size(); ++k) r.push_back(x[5 * k] + scale * (offset + drift * T.t[k] / T.t.back()));
    return r;
}

struct Unexplained {
    FitTarget T = biosidGrid();
    ModelCandidate nom = candidate("nominal", 5, 0), rec = candidate("recalibrate", 0, 0);
    DiagnosisResult R;
    Unexplained() {
        R.threshold = 10;
        R.min_change = 0.02;
        R.verdict = "none";
        R.verdict_text = "none: the model is adequate";
    }
    // The nominal model's residual per channel (model - reference) and the rule.
    void check(const std::vector<std::vector<double>>& r) {
        const std::vector<double> input(T.t.size(), 0.0);
        double obj = 0;
        for (size_t c = 0; c < r.size(); ++c) {
            R.residuals.push_back(testResidual(T, c, input, r[c], "nominal"));
            double ss = 0;
            for (double v : r[c]) ss += v * v / (T.scale[c] * T.scale[c]);
            obj += ss / static_cast<double>(r[c].size()) / static_cast<double>(r.size());
        }
        nom.fit.best.objective = obj;
        rec.fit.best.objective = obj;
        checkUnexplained(nom, rec, {}, R);
    }
};

// Issue 15's defect: an effect-free lab record (30 dB, AR(1) 3 ms, CFC 60,
// 2 % offset, 1.5 % drift) fails Ljung-Box in both channels at the grid's
// 2 ms (its correlation there is exp(-2/3) = 0.5 before the filter), so the
// old rule read "unexplained". Its structured part is the noise smoothed
// over 20 ms: about sigma sqrt(2 corr / W) = 3.2 % x 0.55 = 1.7 % of RMS
// at most (asserted below 1.7 %; the floor is 2 %), and its peak that of a
// Gaussian (below 6 robust sd). It must read "none" and say why.
TEST(Verdict, LabNoiseThatFailsLjungBoxIsNotUnexplained) {
    Unexplained u;
    std::mt19937_64 g(15);
    u.check({labNoise(u.T, u.T.scale[0], 30, 3e-3, 60, 0.02, 0.015, g), labNoise(u.T, u.T.scale[1], 30, 3e-3, 60, -0.02, -0.015, g)});
    for (const auto& rs : u.R.residuals) {
        EXPECT_FALSE(rs.white) << rs.channel << ": Ljung-Box Q " << rs.ljung_box_q << " (the old rule's structure)";
        // Below 1.7 % of the RMS: 0.34 deg on hp_rotation, 0.34 N m on hn_moment.
        EXPECT_LT(rs.structured, 0.017) << rs.channel;
        EXPECT_LT(rs.peak_over_noise, kPeakOverNoise) << rs.channel;
    }
    EXPECT_GT(u.nom.fit.best.objective, 1e-4) << "above the 1 % misfit the old rule also asked for";
    EXPECT_EQ(u.R.verdict_whiteness_only, "unexplained");
    EXPECT_EQ(u.R.verdict, "none") << u.R.verdict_text;
    EXPECT_NE(u.R.verdict_text.find("below the floor of 2 %"), std::string::npos) << u.R.verdict_text;
    EXPECT_NE(u.R.verdict_text.find("read as noise"), std::string::npos) << u.R.verdict_text;
}

// The same noise on a misfit a missing mechanism leaves: a 10 Hz
// oscillation decaying over 100 ms, 5 % of the RMS (1 deg, 1 N m; the
// truth bench's out-of-catalog draws change the RMS by 5 % or more). Its
// structured part is most of the misfit (20 ms is a fifth of its period:
// a moving average keeps sinc(0.2) = 94 %; the offset-and-slope fit takes
// the part of the decay a line follows): above 3.5 %, 0.7 deg and 0.7 N m,
// well above the floor.
TEST(Verdict, AMisfitAboveTheFloorOnLabNoiseIsUnexplained) {
    Unexplained u;
    std::mt19937_64 g(15);
    std::vector<std::vector<double>> r;
    for (size_t c = 0; c < 2; ++c) {
        r.push_back(labNoise(u.T, u.T.scale[c], 30, 3e-3, 60, 0.02, 0.015, g));
        double ss = 0;
        std::vector<double> m(u.T.t.size());
        for (size_t k = 0; k < m.size(); ++k) {
            m[k] = std::exp(-u.T.t[k] / 0.1) * std::sin(2 * M_PI * 10 * u.T.t[k]);
            ss += m[k] * m[k];
        }
        const double a = 0.05 * u.T.scale[c] / std::sqrt(ss / static_cast<double>(m.size()));
        for (size_t k = 0; k < m.size(); ++k) r[c][k] += a * m[k];
    }
    u.check(r);
    for (const auto& rs : u.R.residuals) EXPECT_GT(rs.structured, 0.035) << rs.channel;
    EXPECT_EQ(u.R.verdict, "unexplained") << u.R.verdict_text;
    EXPECT_NE(u.R.verdict_text.find("at or above the 2 % floor"), std::string::npos) << u.R.verdict_text;
}

// A joint stop's impact: a 10 ms half-sine on hn_moment (the stop's
// torque, 0.2 x the RMS, 4 N m) at 60 ms, on the same noise. Smoothed
// over 20 ms it is below the floor (its RMS over the record is 0.2
// sqrt(10 / 2 / 200) = 3.2 %; its 20 ms average at most 0.2 x 2/pi x
// 10/20 = 6.4 % over about 20 ms of 200: 6.4 % x sqrt(20 / 200 / 2) =
// 1.4 %), so the size gate alone would call it noise; but 4 N m against
// noise of sd 3.2 % (0.64 N m before the filter) is above the 6 robust sd
// no stationary noise reaches. It must stay "unexplained".
TEST(Verdict, AShortEventBelowTheFloorIsUnexplainedByItsPeak) {
    Unexplained u;
    std::mt19937_64 g(15);
    std::vector<std::vector<double>> r = {labNoise(u.T, u.T.scale[0], 30, 3e-3, 60, 0.02, 0.015, g),
                                          labNoise(u.T, u.T.scale[1], 30, 3e-3, 60, -0.02, -0.015, g)};
    for (size_t k = 0; k < u.T.t.size(); ++k)
        if (u.T.t[k] >= 0.060 && u.T.t[k] <= 0.070) r[1][k] += 0.2 * u.T.scale[1] * std::sin(M_PI * (u.T.t[k] - 0.060) / 0.010);
    u.check(r);
    for (const auto& rs : u.R.residuals) EXPECT_LT(rs.structured, u.R.min_change) << rs.channel;
    EXPECT_GT(u.R.residuals[1].peak_over_noise, kPeakOverNoise);
    EXPECT_EQ(u.R.verdict, "unexplained") << u.R.verdict_text;
    EXPECT_NE(u.R.verdict_text.find("a peak no stationary noise reaches"), std::string::npos) << u.R.verdict_text;
}

// checkNamedResiduals on a named effect's own residuals: the same lab
// noise (30 dB, AR(1) 3 ms, CFC 60, offset, drift), and with the 10 Hz
// misfit of AMisfitAboveTheFloorOnLabNoiseIsUnexplained (5 % of the RMS,
// structured part above 3.5 %) left over: what an effect that bends
// towards a mechanism the catalog lacks leaves (issue 15: VDT B9 dry
// friction named rotational_quadratic_damping at 0.960, its residual on
// head_accel_x 5.1 % structured).
struct Named {
    FitTarget T = biosidGrid();
    std::vector<ModelCandidate> eff = {candidate("rotational_quadratic_damping", -20, 0.024)};
    DiagnosisResult R;
    Named() {
        R.min_change = 0.02;
        R.verdict = R.best_id = "rotational_quadratic_damping";
        R.verdict_text = "rotational_quadratic_damping: rotational damping grows with speed";
        R.confidence = 0.960;
    }
    void check(bool misfit, double objective = 6.6e-3) {
        std::mt19937_64 g(15);
        const std::vector<double> input(T.t.size(), 0.0);
        for (size_t c = 0; c < 2; ++c) {
            std::vector<double> r = labNoise(T, T.scale[c], 30, 3e-3, 60, 0.02, 0.015, g);
            double ss = 0;
            for (double t : T.t) ss += std::pow(std::exp(-t / 0.1) * std::sin(2 * M_PI * 10 * t), 2);
            const double a = 0.05 * T.scale[c] / std::sqrt(ss / static_cast<double>(T.t.size()));
            if (misfit)
                for (size_t k = 0; k < T.t.size(); ++k) r[k] += a * std::exp(-T.t[k] / 0.1) * std::sin(2 * M_PI * 10 * T.t[k]);
            R.residuals.push_back(testResidual(T, c, input, r, "rotational_quadratic_damping"));
        }
        eff[0].fit.best.objective = objective;  // the draw's: 6.6e-3
        checkNamedResiduals(eff, R);
    }
};

TEST(Verdict, ANameWhoseOwnResidualsAreStructuredIsNotConfident) {
    Named u;
    u.check(true);
    for (const auto& rs : u.R.residuals) EXPECT_GT(rs.structured, 0.035) << rs.channel;
    EXPECT_EQ(u.R.verdict, "rotational_quadratic_damping") << "the name stays: the catalog's nearest";
    EXPECT_DOUBLE_EQ(u.R.confidence, kStructuredNameCap) << u.R.verdict_text;
    EXPECT_DOUBLE_EQ(u.R.confidence_before_residuals, 0.960);
    EXPECT_NE(u.R.verdict_text.find("the catalog may not hold the mechanism"), std::string::npos) << u.R.verdict_text;
}

// The same name on residuals that are the lab noise alone (Ljung-Box fails,
// the structured part below 1.7 %, no peak: what a right name leaves) keeps
// its confidence; so does a structured misfit below the 1e-4 objective (a
// model against its own output: integration-level residuals).
TEST(Verdict, ANameThatLeavesNoiseKeepsItsConfidence) {
    Named u;
    u.check(false);
    for (const auto& rs : u.R.residuals) {
        EXPECT_FALSE(rs.white) << rs.channel;
        EXPECT_LT(rs.structured, 0.017) << rs.channel;
    }
    EXPECT_DOUBLE_EQ(u.R.confidence, 0.960) << u.R.verdict_text;
    EXPECT_TRUE(std::isnan(u.R.confidence_before_residuals));
    Named tiny;
    tiny.check(true, 1e-5);
    EXPECT_DOUBLE_EQ(tiny.R.confidence, 0.960);
}

// The structured part leaves out what a sensor's offset and drift make:
// exactly, to rounding (1e-12 of the RMS); and keeps a slow misfit whole.
TEST(Verdict, TheStructuredPartIgnoresOffsetAndDrift) {
    const FitTarget T = biosidGrid();
    std::vector<double> line, slow;
    for (double t : T.t) {
        line.push_back(0.3 - 1.7 * t);
        slow.push_back(std::cos(2 * M_PI * 5 * t));  // 5 Hz, amplitude 1: RMS 0.707, a 20 ms average keeps sinc(0.1) = 98.4 %
    }
    EXPECT_LT(calcStructuredPart(T.t, line, 1.0), 1e-12);
    EXPECT_LT(calcPeakOverNoise(T.t, line), kPeakOverNoise);  // the rounding the line fit leaves is no event
    EXPECT_NEAR(calcStructuredPart(T.t, slow, 1.0), 0.707 * 0.984, 0.01);
}

}  // namespace
}  // namespace neckval
