// Per-case regression baselines: cases/<id>/expected.json and, beside it,
// cases/<id>/expected_series.csv.
//
// expected.json stores, per variant, the scores of every compared channel
// (ISO/TS 18571 total and sub-scores, Sprague & Geers M, P, C, normalised
// RMS), key values (max and min of every channel with their times) and every
// requirement's value and verdict, plus the tolerances used to compare them,
// each in physical units with its reason. expected_series.csv holds every
// channel's whole series, every variant, on every N-th output sample (N such
// that the stored step is 1 ms), so that a change of curve shape between
// the peaks fails the check too.
//
// Tolerances are measured when the baseline is written: the case is run a
// second time at accuracy 1e-9 and each tolerance is 5x the largest
// difference between the declared-accuracy run and that one (per channel
// over every variant and output sample; per requirement; over all scores),
// with a floor for quantities the accuracy does not move (an input channel).
// A variant whose channel differs by more than the 0.02 % of its peak that
// test_declared_accuracy holds the default variant to (a law switching
// branch at a step end: a jump one or two samples apart) gets its own
// tolerance, and its curve may move by two output samples: each stored
// sample must lie within the tolerance of the new curve's range over +/-
// that time (a tube, as in Modelica's csv-compare).
// Across compilers and libm versions the error-controlled step sequence
// changes, and with it the result by about the integration error; a change
// of model, data or scoring moves it further. A tolerance marked
// "fixed": true in expected.json (set by hand, with its reason) is kept.
//
// Limit: a change of shape narrower than the stored step that moves no
// extremum (the extrema are checked at the full output resolution) passes.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/csv.h"
#include "pipeline/run_case.h"

namespace neckval {

// A run as the baseline sees it: its result.json (makeResultJson()) and its
// series.
struct BaselineRun {
    const nlohmann::json& result;
    const CaseResult& run;
};

// The accuracy of the second run that tolerances are measured against.
constexpr double kBaselineTightAccuracy = 1e-9;
// Stored step of expected_series.csv (every N-th output sample, N >= 1).
constexpr double kBaselineSeriesStep = 1e-3;  // s

struct Baseline {
    nlohmann::json expected;  // expected.json
    std::string series_csv;   // expected_series.csv
};

// `tight` is the same case run at kBaselineTightAccuracy. Per-channel and
// per-requirement tolerances marked "fixed" in `previous` (an older
// expected.json, may be null) are kept.
Baseline makeBaseline(const BaselineRun& run, const BaselineRun& tight, const nlohmann::json& previous);

// The largest deviation of one channel's whole curve from its stored one.
struct CurveDeviation {
    std::string variant, channel, unit;  // unit of the values below
    double time_ms = 0, deviation = 0, tol = 0;
    bool pass = true;
    std::vector<double> t_s, stored, now;  // the stored grid (s), display units
};

struct BaselineCheck {
    bool pass = true;
    int compared = 0, failed = 0;
    std::vector<std::string> lines;  // "ok    sim1 hp_rotation max 75.69 deg (baseline 75.69, tol 0.0021)"
    std::vector<CurveDeviation> curves;
};
// `series` is expected_series.csv as read by readCsv.
BaselineCheck checkBaseline(const BaselineRun& run, const nlohmann::json& expected, const CsvTable& series);

// The run's series on the baseline's grid in expected_series.csv's format
// (what a failing check leaves beside its plots, to diff with the stored).
std::string baselineSeriesCsv(const CaseResult& run, const nlohmann::json& expected);

// Files of a case folder: CASE_DIR/expected.json and the series file it
// names. read throws naming the file when one is missing or malformed.
struct BaselineFiles {
    nlohmann::json expected;
    CsvTable series;
};
BaselineFiles readBaselineFiles(const std::string& case_dir);
void writeBaselineFiles(const std::string& case_dir, const Baseline& b);

}  // namespace neckval
