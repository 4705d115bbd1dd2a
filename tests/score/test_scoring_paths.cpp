// The four scoring paths give the same score for the same pair: the run
// (runCases), the diagnosis' before/after and held-out scores (both call
// scoreSeriesChannel) and the compare verb (compareChannel with its default
// settings). Run on cases/biosid-lateral-hnp's default variant, as loaded,
// and again with a CFC 60 scoring filter: the diagnosis path filters as the
// run does (before this test it did not filter at all).
// Project headers first: glibc <signal.h> defines the macro si_value.
#include "io/spec_io.h"
#include "pipeline/run_case.h"

#include <gtest/gtest.h>

namespace neckval {
namespace {

void expectSameScores(const ChannelScore& run, const ChannelComparison& c) {
    // Bit-identical: one function computes both.
    EXPECT_EQ(run.iso.total, c.iso.total) << run.channel;
    EXPECT_EQ(run.iso.phase, c.iso.phase) << run.channel;
    EXPECT_EQ(run.sprague_geers.C, c.sprague_geers.C) << run.channel;
    EXPECT_EQ(run.rms_error, c.rms_error) << run.channel;
    EXPECT_EQ(run.sim_peak.value, c.sim_peak.value) << run.channel;
    EXPECT_EQ(run.ref_peak.time, c.ref_peak.time) << run.channel;
}

// Runs the case's default variant with scoring CFC `cfc` and checks every
// compared channel's score on the other paths; returns the ISO totals.
std::vector<double> checkPaths(int cfc) {
    CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/biosid-lateral-hnp");
    cs.scoring.cfc = cfc;
    const auto results = runCases({{cs, {cs.default_variant}}}, 1, nullptr);
    const CaseResult& cr = results.at(0);
    const VariantResult& vr = cr.variants.at(0);
    EXPECT_TRUE(vr.ok) << vr.failure;
    EXPECT_FALSE(vr.scores.empty());
    const auto& rt = cr.reference.time();
    const double t0 = std::max(cs.scoring.t_start, rt.front()), t1 = std::min(cs.scoring.t_end, rt.back());
    std::vector<double> totals;
    for (const ChannelScore& sc : vr.scores) {
        // The diagnosis' before/after and held-out path.
        const ChannelComparison d =
            scoreSeriesChannel(cs, vr.series, sc.channel, rt, cr.reference.column(sc.channel).values, t0, t1);
        expectSameScores(sc, d);
        // The compare verb's: its settings are the defaults (no filter), so
        // it gets the same score when the case does not filter either.
        if (cfc == 0) expectSameScores(sc, compareChannel(d.t, d.ref, d.sim, CompareSettings{}));
        totals.push_back(sc.iso.total);
    }
    return totals;
}

TEST(ScoringPaths, RunDiagnosisHeldOutAndCompareAgree) {
    const std::vector<double> unfiltered = checkPaths(0), filtered = checkPaths(60);
    ASSERT_EQ(unfiltered.size(), filtered.size());
    // The filter changes the scores (else the CFC 60 check above proves nothing).
    bool changed = false;
    for (size_t i = 0; i < unfiltered.size(); ++i) changed |= unfiltered[i] != filtered[i];
    EXPECT_TRUE(changed);
}

}  // namespace
}  // namespace neckval
