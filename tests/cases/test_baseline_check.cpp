// The regression check's rules on small hand-made result/baseline pairs:
// a peak's time is held to 0.2 ms plus its spread (a sharp peak that moves
// 1 ms fails; a flat top whose argmax jumps does not), and the ISO 18571
// phase score may move by one sample of shift, not two.
#include <gtest/gtest.h>

#include "pipeline/baseline.h"

using nlohmann::json;
using namespace neckval;

namespace {

json run(double peakTime, double spread, double phase, int samples = 2001) {
    json keys = {{"hp", {{"unit", "deg"}, {"max", 70.0}, {"max_time_ms", peakTime}, {"max_spread_ms", spread},
                         {"min", -30.0}, {"min_time_ms", 150.0}, {"min_spread_ms", 0.3}}}};
    json iso = {{"total", 0.9}, {"corridor", 0.9}, {"phase", phase}, {"magnitude", 0.9}, {"slope", 0.9},
                {"grade", "excellent"}};
    return {{"case", "test"}, {"variants", json::array({{{"name", "v"},
                                       {"ok", true},
                                       {"scores", json::array({{{"channel", "hp"}, {"samples", samples}, {"iso18571", iso}}})},
                                       {"key_values", keys},
                                       {"requirements", json::array()}}})}};
}

json baseline(double peakTime, double spread, double phase) {
    json b = makeBaseline(run(peakTime, spread, phase), json());
    return b;
}

bool passes(const json& r, const json& e) { return checkBaseline(r, e).pass; }

}  // namespace

TEST(BaselineCheck, SharpPeakTimeHeldToTwoTenthsOfAMillisecond) {
    const json e = baseline(70.0, 0.3, 0.95);
    EXPECT_TRUE(passes(run(70.4, 0.3, 0.95), e));   // within 0.2 + 0.3 ms
    EXPECT_FALSE(passes(run(71.0, 0.3, 0.95), e));  // a real 1 ms shift
}

TEST(BaselineCheck, FlatTopTimeIsHeldOnlyToItsSpread) {
    // A plateau 30 ms long: its argmax may sit anywhere on it.
    const json e = baseline(40.0, 30.0, 0.95);
    EXPECT_TRUE(passes(run(65.0, 30.0, 0.95), e));
    EXPECT_FALSE(passes(run(90.0, 30.0, 0.95), e));  // beyond the plateau
}

TEST(BaselineCheck, PhaseScoreMayFlipOneSampleOfShiftNotTwo) {
    // 2001 samples, eps_P* = 0.2 N: one sample of shift = 1/400.2 of phase.
    const double step = 1.0 / (0.2 * 2001);
    const json e = baseline(70.0, 0.3, 0.95);
    EXPECT_TRUE(passes(run(70.0, 0.3, 0.95 - step), e));
    EXPECT_FALSE(passes(run(70.0, 0.3, 0.95 - 2 * step), e));
}
