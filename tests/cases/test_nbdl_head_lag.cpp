// Issue 14's "the head lag is reproduced", on the variant calibrated_lag
// (params/nbdl-frontal-lag.toml: fitted on the 15 g runs LX1635-37 only,
// six head channels and head_lag; README "The head lag reproduced"):
// the head lag (neck-line angle minus head angle) peaks at 20 deg or more
// within 15 ms of the volunteers' mean peak time, at 15 g (a fitted
// channel: a calibration target) and at 12 g (never fitted: a prediction).
// The volunteers' figures are read from the cases' reference files (the
// pointwise mean of the runs; head_lag DERIVED with the model's geometry,
// cases/nbdl-frontal-15g/README.md), never typed in.
// And the head-rotation criterion: the 15 g peak inside the runs'
// range (met); the 12 g peak below the runs' range (NOT met: the ...Conflict
// test asserts our number so the README's cannot go stale).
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
};
const LagRun& lagRun(const std::string& caseId) {
    static std::map<std::string, LagRun> cache;
    auto it = cache.find(caseId);
    if (it != cache.end()) return it->second;
    const CaseSpec cs = loadCase(kSrc + "/cases/" + caseId);
    const auto r = runCases({{cs, {"calibrated_lag"}}}, 1).front();
    EXPECT_TRUE(r.variants.front().ok) << caseId;
    return cache[caseId] = LagRun{r.variants.front().series, r.reference, r.runs};
}

Peak modelPeak(const std::string& caseId, const std::string& ch) {
    const auto& s = lagRun(caseId).model;
    return peakOf(s.t, s.get(ch).values);
}
Peak meanPeak(const std::string& caseId, const std::string& ch) {
    const auto& m = lagRun(caseId).mean;
    return peakOf(m.time(), m.column(ch).values);
}

// The figures: a peak of at least 20 deg, within 15 ms of the
// volunteers' mean peak time (15 g: 37.0 deg at 105.0 ms; 12 g: 31.7 deg at
// 110.0 ms). Ours: 26.6 deg at 105.5 ms and 23.7 deg at 110.5 ms.
void expectLagReproduced(const std::string& caseId) {
    const Peak model = modelPeak(caseId, "head_lag"), vol = meanPeak(caseId, "head_lag");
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

// CONFLICT with the criterion, documented: at 12 g the model's head
// rotation peak (61.8 deg) lies BELOW the ten runs' peaks (71.6-98.2 deg),
// by more than 5 deg; the compliant shear that gives the lag at both
// severities lets the 15 g-fitted reflex hold the head too early at 12 g.
TEST(NbdlHeadLag, HeadRotationPeakBelowTheRunsAt12gConflict) {
    ASSERT_EQ(lagRun("nbdl-frontal-12g").runs.size(), 10u);
    const double p = modelPeak("nbdl-frontal-12g", "head_rot_y").value;
    EXPECT_LT(p, runPeakRange("nbdl-frontal-12g").first - 5 * kDeg) << p / kDeg << " deg";
}

}  // namespace
}  // namespace neckval
