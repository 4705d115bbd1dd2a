// Issue 14's "the head lag is reproduced", on the variant calibrated_lag
// (params/nbdl-frontal-lag.toml: fitted on the 15 g runs LX1635-37 only,
// six head channels and head_lag; README "The head lag reproduced"):
// the head lag (neck-line angle minus head angle) peaks at 20 deg or more
// within 15 ms of the volunteers' mean peak time, at 15 g (a fitted
// channel: a calibration target) and at 12 g (never fitted: a prediction).
// The volunteers' figures are read from the cases' reference files (the
// pointwise mean of the runs; head_lag DERIVED with the model's geometry,
// cases/nbdl-frontal-15g/README.md), never typed in.
// And the issue's head-rotation criterion: the 15 g peak inside the runs'
// range (met); the 12 g peak below the runs' range (NOT met: the ...Conflict
// test asserts our number so the README's cannot go stale). The same on
// variant calibrated_stop (a chin-chest / end-of-range stop added and
// refitted on 15 g): lag and 15 g met, 12 g still below the runs. And on
// variant calibrated (since stop 25: calibrated_stop's model on the
// measured T1 z and rotation, refitted on 15 g): every criterion met.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "io/spec_io.h"
#include "pipeline/run_case.h"

namespace neckval {
namespace {

const std::string kSrc = NECKVAL_SOURCE_DIR;
constexpr double kDeg = M_PI / 180.0, kMs = 1e-3;
constexpr double kScoredEnd = 0.2;  // s, the cases' scoring interval 0-200 ms

struct Peak {
    double value = -INFINITY, time = 0;
};
Peak peakOf(const std::vector<double>& t, const std::vector<double>& v) {
    Peak p;
    for (size_t k = 0; k < t.size(); ++k)
        if (t[k] <= kScoredEnd + 1e-9 && std::isfinite(v[k]) && v[k] > p.value) p = {v[k], t[k]};
    return p;
}

struct LagRun {
    Series model;
    CsvTable mean;
    std::vector<CsvTable> runs;
    std::vector<ChannelScore> scores;         // against the mean of the runs
    std::vector<RunChannelScore> run_scores;  // against each run (the mean pulse)
};
const LagRun& lagRun(const std::string& caseId, const std::string& variant = "calibrated_lag") {
    static std::map<std::string, LagRun> cache;
    const std::string key = caseId + "|" + variant;
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    const CaseSpec cs = loadCase(kSrc + "/cases/" + caseId);
    const auto r = runCases({{cs, {variant}}}, 1).front();
    EXPECT_TRUE(r.variants.front().ok) << caseId << " " << variant;
    const VariantResult& v = r.variants.front();
    return cache[key] = LagRun{v.series, r.reference, r.runs, v.scores, v.run_scores};
}

Peak modelPeak(const std::string& caseId, const std::string& ch, const std::string& variant = "calibrated_lag") {
    const auto& s = lagRun(caseId, variant).model;
    return peakOf(s.t, s.get(ch).values);
}
Peak meanPeak(const std::string& caseId, const std::string& ch) {
    const auto& m = lagRun(caseId).mean;
    return peakOf(m.time(), m.column(ch).values);
}

// The issue's figures: a peak of at least 20 deg, within 15 ms of the
// volunteers' mean peak time (15 g: 37.0 deg at 105.0 ms; 12 g: 31.7 deg at
// 110.0 ms). Ours: 26.6 deg at 105.5 ms and 23.7 deg at 110.5 ms.
void expectLagReproduced(const std::string& caseId, const std::string& variant = "calibrated_lag") {
    SCOPED_TRACE(variant);
    const Peak model = modelPeak(caseId, "head_lag", variant), vol = meanPeak(caseId, "head_lag");
    EXPECT_GE(model.value, 20 * kDeg) << caseId << ": head lag peak " << model.value / kDeg << " deg";
    EXPECT_NEAR(model.time, vol.time, 15 * kMs) << caseId << ": model peak at " << model.time / kMs
                                                << " ms, volunteers' mean at " << vol.time / kMs << " ms";
    // The volunteers' own mean lag is the larger: the lag is not overshot.
    EXPECT_LT(model.value, vol.value) << caseId;
}

TEST(NbdlHeadLag, ReproducedAt15g) { expectLagReproduced("nbdl-frontal-15g"); }
TEST(NbdlHeadLag, ReproducedAt12gNeverFitted) { expectLagReproduced("nbdl-frontal-12g"); }

// The range of the runs' own head rotation peaks (0-200 ms).
std::pair<double, double> runPeakRange(const std::string& caseId) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& r : lagRun(caseId).runs) {
        const double p = peakOf(r.time(), r.column("head_rot_y").values).value;
        lo = std::min(lo, p), hi = std::max(hi, p);
    }
    return {lo, hi};
}

// 15 g: the model's head rotation peak (82.5 deg) inside the five runs'
// peaks (80.8-93.5 deg): the head comes back, unlike the nine-channel fit of
// calibrated_active's model (README).
TEST(NbdlHeadLag, HeadRotationPeakInsideTheRunsAt15g) {
    ASSERT_EQ(lagRun("nbdl-frontal-15g").runs.size(), 5u);
    const auto [lo, hi] = runPeakRange("nbdl-frontal-15g");
    const double p = modelPeak("nbdl-frontal-15g", "head_rot_y").value;
    EXPECT_GT(p, lo);
    EXPECT_LT(p, hi);
}

// CONFLICT with the issue's criterion, documented: at 12 g the model's head
// rotation peak (61.8 deg) lies BELOW the ten runs' peaks (71.6-98.2 deg),
// by more than 5 deg; the compliant shear that gives the lag at both
// severities lets the 15 g-fitted reflex hold the head too early at 12 g.
TEST(NbdlHeadLag, HeadRotationPeakBelowTheRunsAt12gConflict) {
    ASSERT_EQ(lagRun("nbdl-frontal-12g").runs.size(), 10u);
    const double p = modelPeak("nbdl-frontal-12g", "head_rot_y").value;
    EXPECT_LT(p, runPeakRange("nbdl-frontal-12g").first - 5 * kDeg) << p / kDeg << " deg";
}

// Issue 14, the rotation that saturates with severity (README "The head
// rotation range limit"): variant calibrated_stop (calibrated in stops
// 23-24), calibrated_lag's model
// plus a unilateral stop on the head's flexion relative to T1 (chin-chest
// contact / end of the flexion range, law rotational_stop), all eight
// parameters fitted on the 15 g runs LX1635-37 only
// (params/nbdl-frontal-stop.toml). The lag criterion still holds at both
// severities (ours: 27.0 deg at 105.0 ms, 23.7 deg at 110.0 ms).
TEST(NbdlHeadRotationStop, LagReproducedAt15g) { expectLagReproduced("nbdl-frontal-15g", "calibrated_stop"); }
TEST(NbdlHeadRotationStop, LagReproducedAt12gNeverFitted) { expectLagReproduced("nbdl-frontal-12g", "calibrated_stop"); }

// 15 g: the head rotation peak (84.2 deg) inside the runs' peaks (80.8-93.5
// deg), and the stop carries it: it closes after the lag peak (at 156.5 ms
// against 105 ms; the lag is not the stop's doing) and pushes back with
// more than 5 N m (20.8 N m at 168 ms; the head weight's moment about the
// condyles at rest is 1.08 N m: a real contact, not a graze).
// The stop's first closing: its moment and time (INFINITY: never closes).
Peak firstClosing(const Series& s) {
    const auto& m = s.get("chin_chest_moment").values;
    for (size_t k = 0; k < s.t.size(); ++k)
        if (m[k] > 1e-3) return {m[k], s.t[k]};  // 1 mN m: above round-off
    return {0, INFINITY};
}
TEST(NbdlHeadRotationStop, PeakInsideTheRunsAt15gAndTheStopCarriesIt) {
    const std::string c = "nbdl-frontal-15g";
    const auto [lo, hi] = runPeakRange(c);
    const double p = modelPeak(c, "head_rot_y", "calibrated_stop").value;
    EXPECT_GT(p, lo) << p / kDeg << " deg";
    EXPECT_LT(p, hi) << p / kDeg << " deg";
    const Series& s = lagRun(c, "calibrated_stop").model;
    const double closing = firstClosing(s).time;
    EXPECT_GT(closing, modelPeak(c, "head_lag", "calibrated_stop").time + 30 * kMs) << closing / kMs << " ms";
    EXPECT_GT(peakOf(s.t, s.get("chin_chest_moment").values).value, 5.0);
}

// CONFLICT with the issue's criterion, documented: at 12 g the 15 g-fitted
// stop never closes (the head stays 13 deg short of it), so the range limit
// cannot lift the 12 g peak, which stays BELOW the ten runs' (66.9 deg
// against 71.6-98.2 deg). The gap asserted is 2 deg (measured 4.7): more
// than the peak moves with the integrator's accuracy (< 0.1 deg) and a
// fraction of the fitted stop angle's standard error (3.8 deg), so the test
// fails if the model reaches the runs or comes within 2 deg of them.
TEST(NbdlHeadRotationStop, PeakBelowTheRunsAt12gConflict) {
    const std::string c = "nbdl-frontal-12g";
    ASSERT_EQ(lagRun(c, "calibrated_stop").runs.size(), 10u);
    const double p = modelPeak(c, "head_rot_y", "calibrated_stop").value;
    EXPECT_LT(p, runPeakRange(c).first - 2 * kDeg) << p / kDeg << " deg";
    const Series& s = lagRun(c, "calibrated_stop").model;
    EXPECT_LT(peakOf(s.t, s.get("chin_chest_moment").values).value, 1e-3);  // N m: open over 0-200 ms
}

// Stop 24 (15 g README "A vestibular drive, tested and not adopted"):
// variant calibrated_vestibular, the reflex step replaced by a drive
// proportional to the head's sensed acceleration, fitted on the 15 g runs
// LX1635-37 only (params/nbdl-frontal-vestibular.toml). The fitted gain
// saturates the excitation at both severities, so the 12 g peak stays
// below the runs (68.2 deg against 71.6-98.2): the conflict documented.
// The lag criterion holds (29.8 deg at 103.5 ms; 25.3 deg at 108.0 ms).
TEST(NbdlVestibularDrive, LagReproducedAtBothSeverities) {
    expectLagReproduced("nbdl-frontal-15g", "calibrated_vestibular");
    expectLagReproduced("nbdl-frontal-12g", "calibrated_vestibular");
}
TEST(NbdlVestibularDrive, PeakBelowTheRunsAt12gConflict) {
    const std::string c = "nbdl-frontal-12g";
    const double p = modelPeak(c, "head_rot_y", "calibrated_vestibular").value;
    EXPECT_LT(p, runPeakRange(c).first - 2 * kDeg) << p / kDeg << " deg";
}

// Stop 25 (15 g README "The range limit on a turning T1"): variant
// calibrated, calibrated_stop's model with the base driven by the measured
// T1 z and rotation about the T1 origin, all eight parameters refitted on
// the 15 g runs LX1635-37 only (params/nbdl-frontal-t1stop.toml). The
// volunteers' head turns at most 69.8 deg (15 g) and 70.3 deg (12 g)
// relative to T1 (the mean curves' head_rot_y minus T1 rotation): the T1 rotation
// carries the lab peaks' difference. Issue 14's criteria, each asserted.
TEST(NbdlTurningT1, LagReproducedAtBothSeverities) {
    expectLagReproduced("nbdl-frontal-15g", "calibrated");  // 27.2 deg at 103.5 ms
    expectLagReproduced("nbdl-frontal-12g", "calibrated");  // 22.1 deg at 108.0 ms, never fitted
}

// The head rotation peak inside the runs' peaks at both severities (15 g
// 92.9 deg in 80.8-93.5; 12 g 76.5 deg in 71.6-98.2, never fitted). The
// 15 g margin is thin (0.6 deg): the peak moves < 0.1 deg with the
// integrator's accuracy, but two other local minima of the same fit
// (objective 0.683 and 0.688 against the shipped 0.679) put it at 95.7-95.9
// deg, outside (README). So this asserts the shipped set, not the model.
TEST(NbdlTurningT1, PeakInsideTheRunsAtBothSeverities) {
    for (const std::string c : {"nbdl-frontal-15g", "nbdl-frontal-12g"}) {
        const auto [lo, hi] = runPeakRange(c);
        const double p = modelPeak(c, "head_rot_y", "calibrated").value;
        EXPECT_GT(p, lo) << c << ": " << p / kDeg << " deg";
        EXPECT_LT(p, hi) << c << ": " << p / kDeg << " deg";
    }
}

// At 15 g the stop carries the peak (closes after the lag peak, pushes back
// with 44.9 N m at 178.5 ms); at 12 g the head only just reaches it (closes
// at 192.5 ms, 2.5 ms before the 195 ms peak, 3.7 N m at the peak): the
// 12 g peak is the mid-range neck's on the turning base, ended by the
// limit. Bounds: closing within 15 ms before the 12 g peak, under 10 N m
// there (a touch: the 15 g contact is 12x that).
TEST(NbdlTurningT1, TheStopCarriesThe15gPeakAndEndsThe12g) {
    const Series& s15 = lagRun("nbdl-frontal-15g", "calibrated").model;
    EXPECT_GT(firstClosing(s15).time, modelPeak("nbdl-frontal-15g", "head_lag", "calibrated").time + 30 * kMs);
    EXPECT_GT(peakOf(s15.t, s15.get("chin_chest_moment").values).value, 5.0);  // N m (head weight: 1.08 N m)
    const Series& s12 = lagRun("nbdl-frontal-12g", "calibrated").model;
    const Peak rot12 = modelPeak("nbdl-frontal-12g", "head_rot_y", "calibrated");
    const double closing = firstClosing(s12).time;
    EXPECT_LE(closing, rot12.time) << closing / kMs << " ms";
    EXPECT_GT(closing, rot12.time - 15 * kMs) << closing / kMs << " ms";
    double atPeak = 0;  // N m, the stop moment at the 12 g peak
    for (size_t k = 0; k < s12.t.size(); ++k)
        if (std::abs(s12.t[k] - rot12.time) < 1e-9) atPeak = s12.get("chin_chest_moment").values[k];
    EXPECT_LT(atPeak, 10.0);
}

// Issue 14's R criteria: the mean ISO/TS 18571 R over the six head
// channels (0-200 ms) at least 0.82 on each 15 g run not fitted (LX1638
// 0.824, LX1639 0.872) and at least 0.80 at 12 g against the mean (0.838;
// its ten runs 0.809 on average).
const std::vector<std::string> kSixHeadChannels = {"head_accel_x", "head_accel_z", "head_angaccel_y",
                                                   "head_disp_x", "head_disp_z", "head_rot_y"};
double sixChannelR(const LagRun& r, const std::string& run) {
    double sum = 0;
    int n = 0;
    for (const auto& c : kSixHeadChannels) {
        if (run.empty()) {
            for (const auto& sc : r.scores)
                if (sc.channel == c) sum += sc.iso.total, ++n;
        } else {
            for (const auto& rs : r.run_scores)
                if (rs.channel == c && rs.run == run) sum += rs.r, ++n;
        }
    }
    EXPECT_EQ(n, 6) << run;
    return n ? sum / n : 0;
}
TEST(NbdlTurningT1, HeldOutRunsAndTheOtherSeverityMeetTheIssuesR) {
    const LagRun& r15 = lagRun("nbdl-frontal-15g", "calibrated");
    EXPECT_GE(sixChannelR(r15, "LX1638"), 0.82);
    EXPECT_GE(sixChannelR(r15, "LX1639"), 0.82);
    EXPECT_GE(sixChannelR(lagRun("nbdl-frontal-12g", "calibrated"), ""), 0.80);
}

}  // namespace
}  // namespace neckval
