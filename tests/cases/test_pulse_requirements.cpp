// The 49 CFR 572.7 pendulum requirements on hand-made series whose answer
// is known by hand: the pulse corridor of 572.7(c)(3) (pulse_rise,
// pulse_dwell, pulse_fall, pulse_mean) on piecewise-linear trapezoids with
// every corner on a sample (linear interpolation, and so every crossing
// and the mean, is then exact), each limit broken by one pulse; and the
// pendulum rule of 572.7(b) (no_reversal_before_return) on a speed that
// stays at rest, one that rebounds before the head has returned and one
// that rebounds after.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "pipeline/requirements.h"
#include "pipeline/run_case.h"
#include "signal/cfc.h"

using namespace neckval;

namespace {

constexpr double kG = 9.80665;  // m/s^2 per g
constexpr double kDt = 1e-4;    // s: 0.1 ms, the Part 572 case's output step
constexpr double kPi = 3.14159265358979323846;

// A channel (SI values) on t = 0 .. 0.2 s every 0.1 ms, the linear
// interpolant of the knots {t [ms], y [display]} (0 after the last knot).
std::vector<double> piecewise(const std::vector<std::pair<double, double>>& knots, double to_si, size_t n) {
    std::vector<double> y(n, 0.0);
    for (size_t k = 0; k < n; ++k) {
        const double t = k * kDt * 1e3;  // ms
        for (size_t j = 1; j < knots.size(); ++j)
            if (t >= knots[j - 1].first && t <= knots[j].first) {
                const double f = (t - knots[j - 1].first) / (knots[j].first - knots[j - 1].first);
                y[k] = (knots[j - 1].second + f * (knots[j].second - knots[j - 1].second)) * to_si;
                break;
            }
    }
    return y;
}

struct Fixture {
    CaseSpec cs;
    Series s;
    void add(const std::string& name, const std::string& unit, const std::string& si, std::vector<double> v) {
        ChannelSpec c;
        c.name = name, c.unit = unit, c.si_unit = si;
        cs.channels.push_back(c);
        s.channels.push_back(SeriesChannel{name, unit, si, std::move(v)});
    }
};

constexpr size_t kSamples = 2001;  // 0 .. 0.2 s

// An empty case and series on 0 .. 0.2 s, scored over all of it.
Fixture emptyFixture(const std::string& id) {
    Fixture f;
    f.cs.id = id;
    f.cs.path = "test_pulse_requirements";
    f.cs.scoring.t_start = 0, f.cs.scoring.t_end = 0.2;
    for (size_t k = 0; k < kSamples; ++k) f.s.t.push_back(k * kDt);
    return f;
}

Fixture pulseFixture(const std::vector<std::pair<double, double>>& knots_g) {
    Fixture f = emptyFixture("pulse");
    f.add("a", "g", "m/s^2", piecewise(knots_g, kG, kSamples));
    return f;
}

// 572.7(c)(3): levels 5 g and 20 g; t2 - t1 <= 3 ms; 25 <= t3 - t2 <= 30
// ms; t4 - t3 <= 10 ms; 20 g <= mean over t2..t3 <= 24 g.
RequirementSpec pulseReq(const std::string& kind, double cfc = 0) {
    RequirementSpec r;
    r.id = r.kind = kind;
    r.channel = "a";
    r.low_level = 5 * kG, r.high_level = 20 * kG;
    r.cfc = cfc;
    if (kind == "pulse_rise") r.hi = 0.003;
    if (kind == "pulse_dwell") r.lo = 0.025, r.hi = 0.030;
    if (kind == "pulse_fall") r.hi = 0.010;
    if (kind == "pulse_mean") r.lo = 20 * kG, r.hi = 24 * kG;
    return r;
}

RequirementResult check(const std::string& kind, const Fixture& f, double cfc = 0) {
    return checkRequirement(pulseReq(kind, cfc), f.cs, f.s);
}

// The passing trapezoid: 0 -> 24 g over 0..2.4 ms, 24 g to 27.2 ms, down to
// 0 at 32 ms (4.8 ms fall). By hand: t1 = 2.4 x 5/24 = 0.5 ms, t2 = 2.4 x
// 20/24 = 2.0 ms, t3 = 32 - 4.8 x 20/24 = 28.0 ms, t4 = 32 - 4.8 x 5/24 =
// 31.0 ms; rise 1.5 ms, dwell 26 ms, fall 3 ms; the area over t2..t3 is
// 0.4 x 22 + 24.8 x 24 + 0.8 x 22 = 621.6 g ms, the mean 621.6 / 26 =
// 23.9077 g.
const std::vector<std::pair<double, double>> kTrapezoid = {{0, 0}, {2.4, 24}, {27.2, 24}, {32, 0}};

}  // namespace

TEST(PulseCorridorRequirement, TrapezoidByHand) {
    const Fixture f = pulseFixture(kTrapezoid);
    // Times in ms; every crossing lies on a linear piece: exact to rounding
    // (1e-9 ms).
    const RequirementResult rise = check("pulse_rise", f), dwell = check("pulse_dwell", f),
                            fall = check("pulse_fall", f), mean = check("pulse_mean", f);
    EXPECT_TRUE(rise.pass) << rise.detail;
    EXPECT_NEAR(rise.value, 1.5, 1e-9);
    EXPECT_EQ(rise.value_unit, "ms");
    EXPECT_TRUE(dwell.pass) << dwell.detail;
    EXPECT_NEAR(dwell.value, 26.0, 1e-9);
    EXPECT_NEAR(dwell.lo, 25.0, 1e-12);
    EXPECT_NEAR(dwell.hi, 30.0, 1e-12);
    EXPECT_TRUE(fall.pass) << fall.detail;
    EXPECT_NEAR(fall.value, 3.0, 1e-9);
    // The mean of a piecewise-linear curve by the trapezoid rule is exact:
    // 1e-9 g.
    EXPECT_TRUE(mean.pass) << mean.detail;
    EXPECT_NEAR(mean.value, 621.6 / 26.0, 1e-9);
    EXPECT_EQ(mean.value_unit, "g");
    EXPECT_NE(rise.detail.find("t1 0.50, t2 2.00, t3 28.00, t4 31.00 ms"), std::string::npos) << rise.detail;
}

TEST(PulseCorridorRequirement, EachLimitBrokenByOnePulse) {
    // A 6 ms rise: t1 = 6 x 5/24 = 1.25 ms, t2 = 5.0 ms, t2 - t1 = 3.75 ms > 3.
    const Fixture slow_rise = pulseFixture({{0, 0}, {6.0, 24}, {27.2, 24}, {32, 0}});
    const RequirementResult r1 = check("pulse_rise", slow_rise);
    EXPECT_FALSE(r1.pass);
    EXPECT_NEAR(r1.value, 3.75, 1e-9);
    EXPECT_TRUE(check("pulse_fall", slow_rise).pass);  // the other limits still hold
    // Plateau to 32.2 ms, fall to 37 ms: t3 = 33.0 ms, t3 - t2 = 31 ms > 30.
    const Fixture long_pulse = pulseFixture({{0, 0}, {2.4, 24}, {32.2, 24}, {37, 0}});
    const RequirementResult r2 = check("pulse_dwell", long_pulse);
    EXPECT_FALSE(r2.pass);
    EXPECT_NEAR(r2.value, 31.0, 1e-9);
    // Plateau to 23.2 ms, fall to 28 ms: t3 = 24.0 ms, t3 - t2 = 22 ms < 25.
    const Fixture short_pulse = pulseFixture({{0, 0}, {2.4, 24}, {23.2, 24}, {28, 0}});
    const RequirementResult r3 = check("pulse_dwell", short_pulse);
    EXPECT_FALSE(r3.pass);
    EXPECT_NEAR(r3.value, 22.0, 1e-9);
    // An 18 ms fall from 24 g (14 to 32 ms): t3 = 32 - 18 x 20/24 = 17 ms,
    // t4 = 32 - 18 x 5/24 = 28.25 ms, t4 - t3 = 11.25 ms > 10.
    const Fixture slow_fall = pulseFixture({{0, 0}, {2.4, 24}, {14, 24}, {32, 0}});
    const RequirementResult r4 = check("pulse_fall", slow_fall);
    EXPECT_FALSE(r4.pass);
    EXPECT_NEAR(r4.value, 11.25, 1e-9);
    // 26 g plateau, same corners: t2 = 2.4 x 20/26, t3 = 32 - 4.8 x 20/26;
    // the mean over t2..t3 is above 24 g. By hand: rise piece (2.4 - t2) x
    // 23, plateau 24.8 x 26, fall piece (t3 - 27.2) x 23.
    const Fixture high = pulseFixture({{0, 0}, {2.4, 26}, {27.2, 26}, {32, 0}});
    const double t2 = 2.4 * 20 / 26, t3 = 32 - 4.8 * 20 / 26;
    const double mean_high = ((2.4 - t2) * 23 + 24.8 * 26 + (t3 - 27.2) * 23) / (t3 - t2);
    const RequirementResult r5 = check("pulse_mean", high);
    EXPECT_FALSE(r5.pass);
    EXPECT_NEAR(r5.value, mean_high, 1e-9);
    EXPECT_GT(r5.value, 24.0);
    // Two 24 g humps with a gap down to 0 between (t3 is the LAST fall
    // through 20 g, so the gap lies inside t2..t3): humps 0-10 ms and
    // 18-28 ms, each 0 -> 24 g in 2.4 ms and 24 -> 0 in 2.4 ms. t2 = 2.0,
    // t3 = 28 - 2.0 = 26.0 ms; area over t2..t3: first hump from 2.0 ms
    // (0.4 x 22 + 5.2 x 24 + 2.4 x 12 = 162.4) plus the whole second hump
    // up to 26 ms (2.4 x 12 + 5.2 x 24 + 0.4 x 22 = 162.4): 324.8 g ms over
    // 24 ms = 13.533 g < 20 (and t3 - t2 = 24 ms < 25).
    const Fixture gap = pulseFixture({{0, 0}, {2.4, 24}, {7.6, 24}, {10, 0}, {18, 0}, {20.4, 24}, {25.6, 24}, {28, 0}});
    const RequirementResult r6 = check("pulse_mean", gap);
    EXPECT_FALSE(r6.pass);
    EXPECT_NEAR(r6.value, 324.8 / 24.0, 1e-9);
    EXPECT_NEAR(check("pulse_dwell", gap).value, 24.0, 1e-9);
}

TEST(PulseCorridorRequirement, APulseThatNeverReachesTheHighLevelFailsEveryLimit) {
    // 18 g at most: no t2 or t3.
    const Fixture low = pulseFixture({{0, 0}, {2.4, 18}, {27.2, 18}, {32, 0}});
    for (const char* k : {"pulse_rise", "pulse_dwell", "pulse_fall", "pulse_mean"}) {
        SCOPED_TRACE(k);
        const RequirementResult r = check(k, low);
        EXPECT_FALSE(r.pass);
        EXPECT_TRUE(std::isnan(r.value));
        EXPECT_NE(r.detail.find("never reaches high_level (20 g)"), std::string::npos) << r.detail;
    }
}

TEST(PulseCorridorRequirement, ReadAtItsChannelClass) {
    // cfc = 60 (572.11(e)(2): pendulum acceleration Class 60) reads the
    // pulse filtered by SAE J211-1 App. C at CFC 60, the record first held
    // at its end values (at rest) before and after. The same trapezoid with
    // 50 ms of rest before it, filtered beforehand and read unfiltered, must
    // give the same intervals and mean (they do not depend on where t = 0
    // is): to 1e-4 ms and 1e-4 g, the filter start-up having decayed to
    // ~1e-4 of the pulse within the one CFC period of padding. The filter
    // spreads the onset before the first sample: t1 < 0, and a rise that
    // it lengthens (its 4-pole response at 60 Hz takes milliseconds to
    // climb, against the 1.5 ms of the unfiltered ramp).
    const Fixture f = pulseFixture(kTrapezoid);
    std::vector<std::pair<double, double>> later;
    for (const auto& [t, a] : kTrapezoid) later.push_back({t + 50.0, a});
    Fixture pre = pulseFixture(later);
    pre.s.channels[0].values = filterCfc(pre.s.channels[0].values, kDt, 60, CfcVariant::SaeJ211);
    for (const char* k : {"pulse_rise", "pulse_dwell", "pulse_fall", "pulse_mean"}) {
        SCOPED_TRACE(k);
        EXPECT_NEAR(check(k, f, 60).value, check(k, pre).value, 1e-4);
    }
    const RequirementResult rise = check("pulse_rise", f, 60);
    EXPECT_GT(rise.value, 1.5 + 0.5);
    EXPECT_NE(rise.detail.find("t1 -"), std::string::npos) << rise.detail;
    EXPECT_NE(rise.detail.find("CFC 60"), std::string::npos);
}

namespace {

// The pendulum rule on a speed v (m/s, shown in m/s) and a chordal
// displacement d (m, shown in in): d = 0.14 m x sin(pi t / 0.12 s) on
// 0..120 ms (the head out and back), 0 after; it falls back to 0.5 in
// (0.0127 m) at t_ret = 120 - (120 / pi) asin(0.0127 / 0.14) = 116.534 ms.
Fixture reversalFixture(const std::vector<std::pair<double, double>>& v_knots) {
    Fixture f = emptyFixture("reversal");
    std::vector<double> d(kSamples, 0.0);
    for (size_t k = 0; k < kSamples; ++k)
        if (f.s.t[k] < 0.12) d[k] = 0.14 * std::sin(kPi * f.s.t[k] / 0.12);
    f.add("v", "m/s", "m/s", piecewise(v_knots, 1.0, kSamples));
    f.add("d", "in", "m", d);
    return f;
}

RequirementResult checkReversal(const Fixture& f) {
    RequirementSpec r;
    r.id = r.kind = "no_reversal_before_return";
    r.channel = "v";
    r.other_channel = "d";
    r.level = 0.5 * 0.0254;  // m: the table's 0.0 +/- 0.5 in
    r.value_tol = 1e-6;      // m/s
    return checkRequirement(r, f.cs, f.s);
}

}  // namespace

TEST(PendulumReversalRequirement, APendulumStoppedAndHeldPasses) {
    // 7 m/s down to 0 at 32 ms, then at rest.
    const RequirementResult r = checkReversal(reversalFixture({{0, 7}, {32, 0}, {200, 0}}));
    EXPECT_TRUE(r.pass) << r.detail;
    EXPECT_NEAR(r.value, 0.0, 1e-12);  // the slowest speed before the return
    EXPECT_NE(r.detail.find("at 116.5 ms"), std::string::npos) << r.detail;
}

TEST(PendulumReversalRequirement, AReboundBeforeTheHeadReturnsFails) {
    // Rebounds to -0.5 m/s at 40 ms (through 0 at 32 ms), long before the
    // head is back (116.5 ms); the first sample below -1e-6 m/s is 32.1 ms.
    const RequirementResult r = checkReversal(reversalFixture({{0, 7}, {32, 0}, {40, -0.5}, {200, -0.5}}));
    EXPECT_FALSE(r.pass);
    EXPECT_NEAR(r.value, -0.5, 1e-12);
    EXPECT_NE(r.detail.find("reverses at 32.1 ms"), std::string::npos) << r.detail;
}

TEST(PendulumReversalRequirement, AReboundAfterTheHeadReturnsPasses) {
    // At rest until 130 ms, then backwards: the rule only asks until 116.5 ms.
    EXPECT_TRUE(checkReversal(reversalFixture({{0, 7}, {32, 0}, {130, 0}, {140, -0.5}, {200, -0.5}})).pass);
}

TEST(PendulumReversalRequirement, AHeadThatNeverReturnsCannotBeChecked) {
    // The scoring interval ends at 100 ms, before d falls back to 0.5 in.
    Fixture f = reversalFixture({{0, 7}, {32, 0}, {200, 0}});
    f.cs.scoring.t_end = 0.1;
    const RequirementResult r = checkReversal(f);
    EXPECT_FALSE(r.pass);
    EXPECT_TRUE(std::isnan(r.value));
    EXPECT_NE(r.detail.find("cannot be checked"), std::string::npos) << r.detail;
}
