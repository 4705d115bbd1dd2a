// The regression check itself.
//
// Rules on small hand-made result/baseline pairs: a peak's time is held to
// two output samples plus its spread (a sharp peak that moves 1 ms fails; a
// flat top whose argmax jumps does not), and the ISO 18571 phase score may
// move by one sample of shift, not two.
//
// Planted changes on a copy of cases/biosid-lateral-hnp (variant sim2, one
// requirement added to the copy) in a temp dir, its baseline written and
// read back through the files `neckval baseline --write` writes: the
// unchanged run passes; a changed requirement value (verdict unchanged), a
// changed curve between the peaks (extrema unchanged) and a changed score
// (the reference moved, the simulation not) each fail, on the quantity
// planted and nothing else.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/spec_io.h"
#include "pipeline/baseline.h"
#include "report/report.h"

namespace fs = std::filesystem;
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
            {"variants", json::array({{{"name", "v"}, {"ok", true}, {"scores", json::array()},
                                       {"key_values", json::object()}, {"requirements", json::array()}}})}};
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
    EXPECT_TRUE(passes(jumpRun(0.0502)));    // two samples later
    EXPECT_FALSE(passes(jumpRun(0.0505)));   // half a millisecond: a real change
    EXPECT_FALSE(passes(jumpRun(0.0500, 0.05)));  // 0.05 N m between the jumps
}

namespace {

const char* kCase = "biosid-lateral-hnp";
const char* kVariant = "sim2";

// A requirement for the copy (the case itself has none): a wide band, so a
// changed value keeps its verdict, which is what the check missed.
const char* kRequirement = R"(
[[requirement]]
id = "peak_rotation"
kind = "peak_within"
channel = "hp_rotation"
lo = { value = 0, unit = "deg" }
hi = { value = 180, unit = "deg" }
text = "test fixture: the head's peak rotation relative to the pendulum lies in a wide band"
provenance = { kind = "assumed", source = "tests/cases/test_baseline_check.cpp, for the planted-change tests" }
)";

// cases/<kCase> and models/ copied under `root` (the case names its model
// as ../../models/...).
std::string copyCase(const fs::path& root) {
    fs::remove_all(root);
    fs::create_directories(root / "cases");
    const fs::path src(NECKVAL_SOURCE_DIR);
    fs::copy(src / "cases" / kCase, root / "cases" / kCase, fs::copy_options::recursive);
    fs::copy(src / "models", root / "models", fs::copy_options::recursive);
    std::ofstream(root / "cases" / kCase / "case.toml", std::ios::app) << kRequirement;
    return (root / "cases" / kCase).string();
}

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
        root_ = new fs::path(fs::temp_directory_path() / ("neckval_planted_" + std::to_string(::getpid())));
        dir_ = new std::string(copyCase(*root_));
        run_ = new CaseRun(runCase(*dir_));
        const CaseRun tight = runCase(*dir_, kBaselineTightAccuracy);
        writeBaselineFiles(*dir_, makeBaseline(run_->view(), tight.view(), json()));
        files_ = new BaselineFiles(readBaselineFiles(*dir_));
    }
    static void TearDownTestSuite() {
        fs::remove_all(*root_);
        delete files_, delete run_, delete dir_, delete root_;
    }
    static BaselineCheck check(const json& expected, const CsvTable& series) {
        const BaselineCheck c = checkBaseline(run_->view(), expected, series);
        for (const auto& l : failing(c)) std::printf("  %s\n", l.c_str());
        return c;
    }
    static fs::path* root_;
    static std::string* dir_;
    static CaseRun* run_;
    static BaselineFiles* files_;
};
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
            EXPECT_NEAR(d.time_ms, ts[kc] * 1e3, 1e-6);   // the bump's centre, a stored sample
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
