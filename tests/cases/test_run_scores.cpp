// The human ceiling and per-run scores (pipeline/run_scores.h) on runs made
// here: run k = (1 + e_k) f(t) with sum(e_k) = 0, so the mean of the OTHER
// runs is (1 - e_k / (n - 1)) f, computed here analytically and scored with
// calcIso18571 directly (a path the code under test does not share). A mean
// that kept run k would be f itself and give another R.
#include <gtest/gtest.h>

#include <cmath>

#include "io/units.h"
#include "pipeline/run_scores.h"
#include "score/iso18571.h"

using namespace neckval;

namespace {

const std::vector<double> kE{-0.30, -0.10, 0.0, 0.15, 0.25};  // sum 0

std::vector<double> grid() {
    std::vector<double> t;
    for (int i = 0; i <= 400; ++i) t.push_back(0.0005 * i);
    return t;
}

double f(double t) { return std::sin(M_PI * t / 0.2) * std::exp(-5 * t); }

CaseSpec spec() {
    CaseSpec cs;
    ChannelSpec ch;
    ch.name = "y";
    ch.compare = true;
    cs.channels = {ch};
    cs.scoring.t_start = 0;
    cs.scoring.t_end = 0.2;
    cs.scoring.cfc = 0;
    for (size_t k = 0; k < kE.size(); ++k) cs.reference.runs.push_back("reference/runs/R" + std::to_string(k) + ".csv");
    return cs;
}

std::vector<CsvTable> runs() {
    std::vector<CsvTable> out;
    const auto t = grid();
    for (double e : kE) {
        CsvTable tab;
        tab.columns.push_back({"time", parseUnit("s"), t});
        std::vector<double> y;
        for (double x : t) y.push_back((1 + e) * f(x));
        tab.columns.push_back({"y", parseUnit("m"), y});
        out.push_back(tab);
    }
    return out;
}

double expectedR(double cmpScale, double refScale) {
    const auto t = grid();
    std::vector<double> ref, cmp;
    for (double x : t) ref.push_back(refScale * f(x)), cmp.push_back(cmpScale * f(x));
    return calcIso18571(t, ref, cmp).total;
}

}  // namespace

TEST(RunScores, CeilingIsEachRunAgainstTheMeanOfTheOthers) {
    const auto sc = scoreHumanCeiling(spec(), runs());
    ASSERT_EQ(sc.size(), kE.size());
    const double n = static_cast<double>(kE.size());
    for (size_t k = 0; k < kE.size(); ++k) {
        EXPECT_EQ(sc[k].run, "R" + std::to_string(k));
        // 1e-9: the same arithmetic up to rounding of the mean.
        EXPECT_NEAR(sc[k].r, expectedR(1 + kE[k], 1 - kE[k] / (n - 1)), 1e-9) << k;
    }
    // The largest deviation from the others scores lowest (magnitude error).
    EXPECT_LT(sc[0].r, sc[2].r);
}

TEST(RunScores, RunWithoutTheColumnIsSkipped) {
    auto rs = runs();
    rs[4].columns.pop_back();  // R4 has no y: left out of y everywhere
    const auto sc = scoreHumanCeiling(spec(), rs);
    ASSERT_EQ(sc.size(), 4u);
    double sumOthers = 0;  // mean of the others among R0..R3 for R0
    for (size_t j = 1; j < 4; ++j) sumOthers += 1 + kE[j];
    EXPECT_NEAR(sc[0].r, expectedR(1 + kE[0], sumOthers / 3), 1e-9);
    rs[3].columns.pop_back();
    rs[2].columns.pop_back();  // two runs left: no ceiling
    EXPECT_TRUE(scoreHumanCeiling(spec(), rs).empty());
}

TEST(RunScores, ModelAgainstEachRun) {
    Series s;
    s.t = grid();
    SeriesChannel c{"y", "m", "m", {}};
    for (double x : s.t) c.values.push_back((1 + kE[3]) * f(x));  // the model is run R3
    s.channels = {c};
    const auto sc = scoreAgainstRuns(spec(), s, runs());
    ASSERT_EQ(sc.size(), kE.size());
    EXPECT_NEAR(sc[3].r, 1.0, 1e-12);  // identical curves
    for (size_t k = 0; k < kE.size(); ++k) EXPECT_NEAR(sc[k].r, expectedR(1 + kE[3], 1 + kE[k]), 1e-9) << k;
}
