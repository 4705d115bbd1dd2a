// The regression check itself.
//
// Rules on small hand-made result/baseline pairs: a peak's time is held to
// two output samples plus its spread (a sharp peak that moves 1 ms fails; a
// flat top whose argmax jumps does not), the ISO 18571 phase score may
// move by one sample of shift, not two, and a jump whose time the accuracy
// places to a sample may move two samples, not five; a "fixed" tolerance
// survives --write.
//
// Planted changes on a copy of cases/biosid-lateral-hnp (variant sim2, one
// requirement added to the copy) in a temp dir, its baseline written and
// read back through the files `neckval baseline --write` writes: the
// unchanged run passes; a changed requirement value (verdict unchanged), a
// changed curve between the peaks (extrema unchanged) and a changed score
// (the reference moved, the simulation not) each fail (and, hand-made, a
// changed injury output), on the quantity
// planted and nothing else. Through the CLI: a planted curve change exits
// non-zero and leaves the new series and the plots in --out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "../robustness/cli_harness.h"
#include "io/spec_io.h"
#include "pipeline/baseline.h"
#include "report/report.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace neckval;

namespace {

json run(double peakTime, double spread, double phase, int samples = 2001) {
    json keys = {{"hp", {{"unit", "deg"}, {"max", 70.0}, {"max_time_ms", peakTime}, {"max_spread_ms", spread}, {"min", -30.0}, {"min_time_ms", 150.0}, {"min_spread_ms", 0.3}}}};
    json iso = {{"total", 0.9}, {"corridor", 0.9}, {"phase", phase}, {"magnitude", 0.9}, {"slope", 0.9}, {"grade", "excellent"}};
    return {{"case", "test"}, {"variants", json::array({{{"name", "v"}, {"ok", true}, {"scores", json::array({{{"channel", "hp"}, {"samples", samples}, {"iso18571", iso}}})}, {"key_values", keys}, {"requirements", json::array()}}})}};
}

// A hand-made run has no series (key values and scores only), 0.1 ms output.
CaseResult noSeries() {
    CaseResult r;
    r.spec.id = "test";
    r.spec.sim.output_dt = 1e-4;
    r.spec.sim.accuracy = 1e-5;
    return r;
}

struct HandMade {
    CaseResult cr = noSeries();
    json expected;
    CsvTable series;
    explicit HandMade(const json& r) {
        const Baseline b = makeBaseline({r, cr}, {r, cr}, json());
        expected = b.expected;
        CsvColumn time;
        time.name = "time";
        time.unit = parseUnit("s");
        time.values = {0.0};
        series.columns.push_back(time);
    }
    bool passes(const json& r) const { return checkBaseline({r, cr}, expected, series).pass; }
};

}  // namespace

TEST(BaselineCheck, SharpPeakTimeHeldToTwoOutputSamples) {
    const HandMade e(run(70.0, 0.3, 0.95));
    EXPECT_TRUE(e.passes(run(70.4, 0.3, 0.95)));   // within 0.2 + 0.3 ms
    EXPECT_FALSE(e.passes(run(71.0, 0.3, 0.95)));  // a real 1 ms shift
}

TEST(BaselineCheck, FlatTopTimeIsHeldOnlyToItsSpread) {
    // A plateau 30 ms long: its argmax may sit anywhere on it.
    const HandMade e(run(40.0, 30.0, 0.95));
    EXPECT_TRUE(e.passes(run(65.0, 30.0, 0.95)));
    EXPECT_FALSE(e.passes(run(90.0, 30.0, 0.95)));  // beyond the plateau
}

TEST(BaselineCheck, PhaseScoreMayFlipOneSampleOfShiftNotTwo) {
    // 2001 samples, eps_P* = 0.2 N: one sample of shift = 1/400.2 of phase.
    const double step = 1.0 / (0.2 * 2001);
    const HandMade e(run(70.0, 0.3, 0.95));
    EXPECT_TRUE(e.passes(run(70.0, 0.3, 0.95 - step)));
    EXPECT_FALSE(e.passes(run(70.0, 0.3, 0.95 - 2 * step)));
}

// Injury outputs are held as requirement values are: a changed HIC15 or
// Nij fails, the unchanged ones pass, and an output the baseline holds but
// the run no longer computes fails.
TEST(BaselineCheck, ChangedInjuryOutputFails) {
    auto withInjury = [](double hic15, double nij) {
        json r = run(70.0, 0.3, 0.95);
        r["variants"][0]["injury"] = {{"hic15", {{"value", hic15}}}, {"nij", {{"max", nij}, {"mode", "NTE"}}}, {"upper_neck", {{"tension", {{"value", 1279.0}, {"unit", "N"}}}}}};
        return r;
    };
    const HandMade e(withInjury(72.2, 0.289));
    EXPECT_TRUE(e.passes(withInjury(72.2, 0.289)));
    EXPECT_FALSE(e.passes(withInjury(72.3, 0.289)));  // HIC15 up by 0.1: the tolerance is 1e-6 of the value here (runs identical)
    EXPECT_FALSE(e.passes(withInjury(72.2, 0.290)));
    EXPECT_FALSE(e.passes(run(70.0, 0.3, 0.95)));  // no injury outputs at all
    EXPECT_EQ(e.expected["variants"]["v"]["injury"]["upper_neck_tension"].get<double>(), 1279.0);
}

namespace {

// One variant, one channel m [N m]: a ramp of 10 N m/s that drops by 5 N m
// at `jump` s (a law switching branch), 0 .. 0.1 s at 0.1 ms output.
CaseResult jumpRun(double jump, double bump = 0) {
    CaseResult r = noSeries();
    VariantResult v;
    v.variant = "v";
    v.ok = true;
    SeriesChannel c{"m", "N m", "N m", {}};
    for (int k = 0; k <= 1000; ++k) {
        const double t = k * 1e-4;
        v.series.t.push_back(t);
        c.values.push_back(10 * t - (t >= jump - 1e-12 ? 5.0 : 0.0) + (std::abs(t - 0.080) < 2e-3 ? bump : 0.0));
    }
    v.series.channels.push_back(c);
    r.variants.push_back(v);
    return r;
}

json jumpResult() {
    return {{"case", "test"},
            {"variants", json::array({{{"name", "v"}, {"ok", true}, {"scores", json::array()}, {"key_values", json::object()}, {"requirements", json::array()}}})}};
}

// The stored series read back from the text makeBaseline wrote.
CsvTable readSeries(const std::string& text, const fs::path& file) {
    std::ofstream(file) << text;
    return readCsv(file.string());
}

}  // namespace

TEST(BaselineCheck, AJumpTheAccuracyPlacesToASampleMayMoveTwoSamplesNoMore) {
    // The tight run jumps one sample later: pointwise the runs differ by the
    // whole 5 N m (far beyond 0.02 % of the peak), so the variant gets a
    // tolerance that lets its curve move by two output samples.
    const json result = jumpResult();
    const CaseResult run = jumpRun(0.0500), tight = jumpRun(0.0501);
    const Baseline b = makeBaseline({result, run}, {result, tight}, json());
    const json& tol = b.expected["tolerances"]["channels"]["m"]["variants"]["v"];
    EXPECT_EQ(tol["time_shift_ms"].get<double>(), 0.2);
    EXPECT_LT(tol["abs"].get<double>(), 0.01);  // N m: the ramp moves 10 N m/s x 0.1 ms = 1e-3 N m
    const fs::path file = fs::temp_directory_path() / ("neckval_jump_" + std::to_string(::getpid()) + ".csv");
    const CsvTable stored = readSeries(b.series_csv, file);
    fs::remove(file);
    auto passes = [&](const CaseResult& r) { return checkBaseline({result, r}, b.expected, stored).pass; };
    EXPECT_TRUE(passes(run));
    EXPECT_TRUE(passes(jumpRun(0.0502)));         // two samples later
    EXPECT_FALSE(passes(jumpRun(0.0505)));        // half a millisecond: a real change
    EXPECT_FALSE(passes(jumpRun(0.0500, 0.05)));  // 0.05 N m between the jumps
    // A tolerance set by hand and marked fixed survives --write; others are re-measured.
    json previous = b.expected;
    previous["tolerances"]["channels"]["m"] = {{"abs", 0.1}, {"unit", "N m"}, {"fixed", true}, {"reason", "by hand"}};
    const Baseline again = makeBaseline({result, run}, {result, tight}, previous);
    EXPECT_EQ(again.expected["tolerances"]["channels"]["m"]["abs"].get<double>(), 0.1);
    EXPECT_EQ(makeBaseline({result, run}, {result, tight}, b.expected).expected["tolerances"], b.expected["tolerances"]);
}

namespace {

const char* kCase = "biosid-lateral-hnp";
const char* kVariant = "sim2";

// A requirement for the copy (the case itself has none): a wide band, so a
// changed value keeps its verdict, which is what the check missed.
const char* kRequirement = R"(
[[requirement]]
id = "peak_rotation"
role = "gating"
kind = "peak_within"
channel = "hp_rotation"
lo = { value = 0, unit = "deg" }
hi = { value = 180, unit = "deg" }
text = "test fixture: the head's peak rotation relative to the pendulum lies in a wide band"
provenance = { kind = "assumed", source = "tests/cases/test_baseline_check.cpp, for the planted-change tests" }
)";

struct CaseRun {
    CaseResult cr;
    json result;
    BaselineRun view() const { return {result, cr}; }
};

CaseRun runCase(const std::string& dir, double accuracy = 0) {
    CaseSpec cs = loadCase(dir);
    if (accuracy > 0) cs.sim.accuracy = accuracy, cs.sim.max_steps = 1e6;
    CaseRun r;
    r.cr = runCases({{cs, {kVariant}}}, 1).front();
    r.result = makeResultJson(r.cr);
    return r;
}

std::vector<std::string> failing(const BaselineCheck& c) {
    std::vector<std::string> f;
    for (const auto& l : c.lines)
        if (l.rfind("FAIL", 0) == 0) f.push_back(l);
    return f;
}

bool allContain(const std::vector<std::string>& lines, const std::string& what) {
    for (const auto& l : lines)
        if (l.find(what) == std::string::npos) return false;
    return !lines.empty();
}

class PlantedChange : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        tree_ = new neckval_test::ScratchTree("planted");
        const fs::path c = tree_->addCase(kCase);
        std::ofstream(c / "case.toml", std::ios::app) << kRequirement;
        root_ = new fs::path(tree_->root());
        dir_ = new std::string(c.string());
        run_ = new CaseRun(runCase(*dir_));
        const CaseRun tight = runCase(*dir_, kBaselineTightAccuracy);
        writeBaselineFiles(*dir_, makeBaseline(run_->view(), tight.view(), json()));
        files_ = new BaselineFiles(readBaselineFiles(*dir_));
    }
    static void TearDownTestSuite() {
        delete files_, delete run_, delete dir_, delete root_, delete tree_;
    }
    static BaselineCheck check(const json& expected, const CsvTable& series) {
        const BaselineCheck c = checkBaseline(run_->view(), expected, series);
        for (const auto& l : failing(c)) std::printf("  %s\n", l.c_str());
        return c;
    }
    static neckval_test::ScratchTree* tree_;
    static fs::path* root_;
    static std::string* dir_;
    static CaseRun* run_;
    static BaselineFiles* files_;
};
neckval_test::ScratchTree* PlantedChange::tree_ = nullptr;
fs::path* PlantedChange::root_ = nullptr;
std::string* PlantedChange::dir_ = nullptr;
CaseRun* PlantedChange::run_ = nullptr;
BaselineFiles* PlantedChange::files_ = nullptr;

}  // namespace

TEST_F(PlantedChange, UnchangedRunPasses) {
    const BaselineCheck c = check(files_->expected, files_->series);
    EXPECT_TRUE(c.pass);
    EXPECT_EQ(c.curves.size(), 6u);  // every channel's whole curve
    EXPECT_GT(c.compared, 20);
    // The stored series is every 10th output sample: 0 .. 200 ms in 1 ms.
    EXPECT_EQ(files_->series.time().size(), 201u);
}

TEST_F(PlantedChange, ChangedRequirementValueFails) {
    json e = files_->expected;
    json& stored = e["variants"][kVariant]["requirements"]["peak_rotation"];
    const double tol = e["tolerances"]["requirements"]["peak_rotation"]["abs"];
    stored["value"] = stored["value"].get<double>() + 3 * tol;  // still inside 0 .. 180 deg: verdict unchanged
    const auto f = failing(check(e, files_->series));
    ASSERT_EQ(f.size(), 1u);
    EXPECT_NE(f[0].find("requirement peak_rotation value"), std::string::npos) << f[0];
    // The issue's plant: the value multiplied by 3 (the verdict kept).
    stored["value"] = stored["value"].get<double>() * 3;
    EXPECT_FALSE(check(e, files_->series).pass);
}

TEST_F(PlantedChange, ChangedCurveBetweenPeaksFails) {
    // A bump of 10 tolerances, 8 ms wide, on hn_moment where it crosses zero
    // between its maximum and its minimum: no extremum moves.
    const json& tolj = files_->expected["tolerances"]["channels"]["hn_moment"];
    const double tol = tolj["abs"], toSi = parseUnit(tolj["unit"].get<std::string>()).to_si;
    const VariantResult& v = run_->cr.variants.front();
    const auto& y = v.series.get("hn_moment").values;
    const auto imax = std::max_element(y.begin(), y.end()) - y.begin();
    const auto imin = std::min_element(y.begin(), y.end()) - y.begin();
    CsvTable planted = files_->series;
    auto& col = const_cast<CsvColumn&>(planted.column(std::string(kVariant) + ".hn_moment"));
    const auto& ts = planted.time();
    size_t kc = 0;  // the stored sample nearest zero between the peaks
    double peak = 0;
    for (size_t k = 0; k < ts.size(); ++k) {
        peak = std::max(peak, std::abs(col.values[k]));
        const bool between = ts[k] > v.series.t[std::min(imax, imin)] && ts[k] < v.series.t[std::max(imax, imin)];
        if (between && (kc == 0 || std::abs(col.values[k]) < std::abs(col.values[kc]))) kc = k;
    }
    ASSERT_GT(kc, 0u);
    const double amp = 10 * tol * toSi;
    ASSERT_LT(amp, 0.1 * peak) << "the bump must leave the extrema alone";
    for (size_t k = 0; k < ts.size(); ++k) {
        const double x = (ts[k] - ts[kc]) / 4e-3;
        if (std::abs(x) < 1) col.values[k] += amp * 0.5 * (1 + std::cos(3.14159265358979 * x));
    }
    const BaselineCheck c = check(files_->expected, planted);
    const auto f = failing(c);
    ASSERT_EQ(f.size(), 1u);
    EXPECT_NE(f[0].find("sim2.hn_moment whole curve"), std::string::npos) << f[0];
    for (const auto& d : c.curves)
        if (d.channel == "hn_moment") {
            EXPECT_FALSE(d.pass);
            EXPECT_NEAR(d.time_ms, ts[kc] * 1e3, 1e-6);      // the bump's centre, a stored sample
            EXPECT_NEAR(d.deviation, -10 * tol, 0.1 * tol);  // this run lacks the bump
            EXPECT_EQ(d.unit, "N m");
        }
}

TEST_F(PlantedChange, ChangedScoreFails) {
    // The reference moves by 1 % on hn_moment, the simulation does not: only
    // that channel's scores may fail.
    const fs::path other = *root_ / "cases" / "score-planted";
    fs::copy(*dir_, other, fs::copy_options::recursive);
    const std::string refPath = (other / "reference" / "sim2_standin.csv").string();
    CsvTable ref = readCsv(refPath);
    std::vector<CsvOutColumn> cols;
    for (auto& c : ref.columns) {
        if (c.name == "hn_moment")
            for (double& x : c.values) x *= 1.01;
        cols.push_back({c.name, c.unit.text, &c.values});
    }
    writeCsvAtomic(refPath, ref.comments, cols);
    const CaseRun changed = runCase(other.string());
    const BaselineCheck c = checkBaseline(changed.view(), files_->expected, files_->series);
    const auto f = failing(c);
    for (const auto& l : f) std::printf("  %s\n", l.c_str());
    EXPECT_FALSE(c.pass);
    EXPECT_TRUE(allContain(f, "sim2 hn_moment score"));
    for (const auto& d : c.curves) EXPECT_TRUE(d.pass) << d.channel;  // the simulation is unchanged
}

TEST(BaselineCli, AFailingCheckLeavesItsSeriesAndAPlotPerFailingChannel) {
    // The whole case through `neckval baseline`: --write, then a bump of
    // 1 N m on sim2's hn_moment in the stored series (86 .. 94 ms, between
    // its peaks); the check must exit non-zero naming that channel, the
    // time, the deviation and the tolerance, and leave the new series and
    // the plots in --out.
    neckval_test::ScratchTree tree("baseline_cli");
    const fs::path c = tree.addCase(kCase);
    const std::string caseArg = std::string("cases/") + kCase;
    const auto w = neckval_test::runNeckval({"baseline", caseArg, "--write", "--jobs", "2"}, tree.root());
    ASSERT_EQ(w.code, 0) << w.err;
    ASSERT_EQ(neckval_test::runNeckval({"baseline", caseArg, "--jobs", "2"}, tree.root()).code, 0);
    auto split = [](const std::string& l) {
        std::vector<std::string> f;
        std::stringstream ss(l);
        for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
        return f;
    };
    std::string text;
    size_t col = 0;
    for (const auto& l : neckval_test::lines(neckval_test::readText(c / "expected_series.csv"))) {
        std::vector<std::string> f = split(l);
        if (l.rfind("time [ms]", 0) == 0)
            col = static_cast<size_t>(std::find(f.begin(), f.end(), "sim2.hn_moment [N m]") - f.begin());
        if (!l.empty() && std::isdigit(static_cast<unsigned char>(l[0]))) {
            ASSERT_LT(col, f.size()) << "no sim2.hn_moment column";
            const double t = std::stod(f[0]);
            if (t >= 86 && t <= 94) f[col] = fmt::format("{:.4f}", std::stod(f[col]) + 1.0);
            text += f[0];
            for (size_t i = 1; i < f.size(); ++i) text += "," + f[i];
            text += "\n";
        } else {
            text += l + "\n";
        }
    }
    neckval_test::writeText(c / "expected_series.csv", text);
    const auto r = neckval_test::runNeckval({"baseline", caseArg, "--out", "out", "--jobs", "2"}, tree.root());
    EXPECT_NE(r.code, 0);
    std::vector<std::string> fails;
    for (const auto& l : neckval_test::lines(r.out))
        if (l.find("FAIL  ") != std::string::npos) fails.push_back(l);
    ASSERT_EQ(fails.size(), 1u) << r.out;
    EXPECT_NE(fails[0].find("sim2.hn_moment whole curve"), std::string::npos) << fails[0];
    EXPECT_NE(fails[0].find("largest deviation -1 N m at"), std::string::npos) << fails[0];
    EXPECT_NE(fails[0].find("(tol "), std::string::npos) << fails[0];
    const fs::path dir = tree.root() / "out" / kCase / "baseline";
    for (const char* f : {"actual_series.csv", "sim2.hn_moment.png", "sim2.hn_moment.gp", "sim2.hn_moment_deviation.png"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_TRUE(fs::exists(tree.root() / "out" / kCase / "sim2" / "series.csv"));  // the report beside the reference
    // The new series differs from the planted one only in the bump's rows.
    auto rows = [](const std::string& t) {  // header and data, without the comments
        std::vector<std::string> out;
        for (const auto& l : neckval_test::lines(t))
            if (l.rfind("#", 0) != 0) out.push_back(l);
        return out;
    };
    const auto now = rows(neckval_test::readText(dir / "actual_series.csv")), stored = rows(text);
    ASSERT_EQ(now.size(), stored.size());
    int differ = 0;
    for (size_t i = 0; i < now.size(); ++i) differ += now[i] != stored[i];
    EXPECT_EQ(differ, 9);  // 86, 87, ..., 94 ms
}
