// Every case's declared integrator accuracy against a 1e-9 solution of the
// same case: each channel of the default variant within 0.02 % of its peak,
// 5x inside the 0.1 % the regression baselines allow. This is the check
// behind the accuracy each case.toml declares (the loosest decade passing
// it, chosen for speed); it also covers the output interpolation (splines
// between step ends with midpoint checks), whose own error is ~0.01 %.
// And the not-a-knot spline itself: exact for a cubic on uneven knots.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/series_compare.h"
#include "io/spec_io.h"
#include "model/builder.h"
#include "sim/simulate.h"

namespace fs = std::filesystem;
using namespace neckval;

namespace {

std::vector<std::string> caseDirs() {
    std::vector<std::string> dirs;
    for (const auto& e : fs::directory_iterator(std::string(NECKVAL_SOURCE_DIR) + "/cases"))
        if (fs::exists(e.path() / "case.toml")) dirs.push_back(e.path().string());
    std::sort(dirs.begin(), dirs.end());
    return dirs;
}

class DeclaredAccuracy : public ::testing::TestWithParam<std::string> {};

TEST_P(DeclaredAccuracy, WithinTwoHundredthsOfAPercentOfATightSolution) {
    const CaseSpec cs = loadCase(GetParam());
    SimbodyModel model(cs.modelFor(cs.default_variant), loadDrive(cs));
    SimulationSettings tight = cs.sim;
    tight.accuracy = 1e-9;
    tight.integrator = "rk-merson";  // the reference from Simbody's explicit method, whatever the case uses
    tight.max_steps = std::max(tight.max_steps, 1e6);
    ASSERT_GT(cs.sim.accuracy, tight.accuracy) << "nothing to check: the case already declares 1e-9";
    SimulationStats st, stTight;
    const Series s = simulate(model, cs.sim, cs.channels, &st);
    const Series ref = simulate(model, tight, cs.channels, &stTight);
    ASSERT_EQ(s.t.size(), ref.t.size());
    std::printf("%s [%s] accuracy %g: %d + %d evaluations (1e-9: %d + %d)\n", cs.id.c_str(),
                cs.default_variant.c_str(), cs.sim.accuracy, st.evaluations, st.output_evaluations,
                stTight.evaluations, stTight.output_evaluations);
    expectWithinTwoHundredthsOfAPercent(s, ref, cs.id);
}

INSTANTIATE_TEST_SUITE_P(Cases, DeclaredAccuracy, ::testing::ValuesIn(caseDirs()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                             std::string n = fs::path(i.param).filename().string();
                             std::replace(n.begin(), n.end(), '-', '_');
                             return n;
                         });

TEST(OutputSpline, ReproducesACubicOnUnevenKnots) {
    const double t[] = {0.0, 0.1, 0.35, 0.4, 0.9, 1.3, 1.31};
    auto y = [](double x) { return 2 - x + 3 * x * x - 1.5 * x * x * x; };
    auto dy = [](double x) { return -1 + 6 * x - 4.5 * x * x; };
    double v[7], m[7];
    for (int i = 0; i < 7; ++i) v[i] = y(t[i]);
    calcSplineSlopes(t, v, 7, m);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(m[i], dy(t[i]), 1e-12) << "knot " << i;
    // Three knots: the parabola's slopes, exact for a quadratic.
    auto p = [](double x) { return 1 + 2 * x - 5 * x * x; };
    double w[3] = {p(t[0]), p(t[1]), p(t[2])}, mp[3];
    calcSplineSlopes(t, w, 3, mp);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(mp[i], 2 - 10 * t[i], 1e-12) << "knot " << i;
}

}  // namespace
