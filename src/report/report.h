// Reports: result.json per case, gnuplot plots (PNG, with the script that redraws it) per channel,
// the simulated series as CSV beside them, and one index.html.
// Everything is written under a temporary name and renamed when complete.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/run_case.h"

namespace neckval {

// A box or band drawn on a plot (display units, time in ms).
struct Overlay {
    double x0, x1, y0, y1;
    std::string label;
    bool pass;
};

// Optional layers under the curves: shaded bands (corridors) and thin grey
// lines (individual reference runs), display units, time in s.
struct PlotBand {
    std::string label;
    std::vector<double> t, lo, hi;
};
struct PlotLine {
    std::string label;
    std::vector<double> t, y;
};
struct PlotExtras {
    std::vector<PlotBand> bands;  // corridors: drawn widest first, so each shows
    std::vector<PlotLine> thin;
    std::string thin_label = "measured runs";
    // What the score saw: the scoring interval (s; outside it is greyed),
    // the ISO/TS 18571 inner and outer corridors around the reference that
    // its corridor sub-score Z uses, and the score itself as a line of text.
    double interval_t0 = 0, interval_t1 = 0;  // none when equal
    std::vector<PlotBand> iso_corridors;      // outer, then inner
    std::string score_label;
    // The first curve drawn heavier (the all-variants plots: the default).
    bool emphasise_first = false;
};

// The pictures' size in pixels; pages show them at this size (no scaling,
// so a 10 pt font stays readable).
inline constexpr int kPlotWidth = 700, kPlotHeight = 480;

// While a PlotBatch is open, plotChannel/plotXY on this thread only write
// their .dat and .gp; draw() runs them all in one gnuplot process (its start
// costs more than a plot) and renames the pictures into place. Plots still
// queued when the batch closes without draw() (an exception) are dropped.
struct PendingPlot;
class PlotBatch {
public:
    PlotBatch();
    ~PlotBatch();
    PlotBatch(const PlotBatch&) = delete;
    PlotBatch& operator=(const PlotBatch&) = delete;
    void draw();

private:
    std::vector<PendingPlot> plots_;
    std::vector<PendingPlot>* previous_;
};

// One plot of time [ms] against one quantity: curves (display units on the
// grid t_s), an optional dashed reference on its own grid, overlays.
// Writes dir/base.png (and the .dat and the .gp that redraws it beside them).
void plotChannel(const std::string& dir, const std::string& base, const std::string& title,
                 const std::string& ylabel, const std::vector<double>& t_s,
                 const std::vector<std::pair<std::string, std::vector<double>>>& curves,
                 const std::vector<double>* ref_t, const std::vector<double>* ref_y,
                 const std::string& ref_label, const std::vector<Overlay>& overlays,
                 const PlotExtras& extras = {});

// An x-y plot (e.g. moment against angle): curves of (x, y) pairs.
void plotXY(const std::string& dir, const std::string& base, const std::string& title, const std::string& xlabel,
            const std::string& ylabel, const std::vector<PlotLine>& curves, const std::vector<PlotLine>& thin);

// The case's result as JSON: scores, checks, key values, provenance. No
// wall-clock times (so the file is byte-identical across runs and threads).
nlohmann::json makeResultJson(const CaseResult& r);

// Writes DIR/<case>/result.json, DIR/<case>/<variant>/series.csv and the
// plots. Returns the relative paths of the plots written (for the index).
struct CaseReportFiles {
    std::string case_id;
    std::vector<std::string> plots;  // relative to DIR
};
CaseReportFiles writeCaseReport(const CaseResult& r, const std::string& dir, int jobs = 1);

// A case folder that could not be loaded: shown as FAILED in the index
// while the rest of the run completes.
struct FailedCase {
    std::string dir, error;
};

struct RunSummary {
    std::vector<const CaseResult*> cases;
    std::vector<FailedCase> failed_cases;
    // Regression status per case id (the baseline check of cases/<id>/
    // expected.json against this run): "pass", "FAIL (...)", "no baseline",
    // "not checked (...)". Cases absent here show "not checked".
    std::map<std::string, std::string> regression;
    double wall_seconds = 0;
    int jobs = 1;
    // Optional extra content per case (e.g. its diagnosis), written into
    // the staging copy of DIR/<case>/ before the swap. The index links
    // DIR/<case>/diagnosis/diagnosis.html when it exists.
    std::function<void(const CaseResult&, const std::string& case_dir)> per_case;
};
// DIR/index.html: the verdict table first (one row a variant), then the
// contents; DIR/<case>/index.html: one page per case (definitions, model
// parameters with their origins, variants as sections with anchors);
// wherever a case's variants are listed, its default_variant comes first,
// marked "(default)";
// DIR/<case>/<variant>/<channel>.html: one page per plot with its numbers.
void writeIndexHtml(const RunSummary& s, const std::string& dir);
void writeCasePages(const CaseResult& r, const RunSummary& s, const std::string& dir);

// The whole report (every case and the index) built in DIR.partial.<pid>
// and then swapped in for DIR, so an interrupted run never leaves a half
// report under DIR and the previous one stays readable until the swap.
// `progress` gets one line per step.
void writeReport(const std::vector<CaseResult>& results, const std::string& dir, RunSummary summary,
                 const std::function<void(const std::string&)>& progress = {});

}  // namespace neckval
