// Report plots: gnuplot scripts (.gp beside their .dat and .png), run in
// batches by one gnuplot process, the PNG renamed into place when drawn.
#include "report/report.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/interrupt.h"
#include "io/parallel.h"
#include "io/units.h"
#include "pipeline/requirements.h"
#include "report/report_util.h"
#include "score/metrics.h"
#include "signal/resample.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace neckval {
using namespace report_detail;

// A plot script and the files it draws into (renamed into place after it).
struct PendingPlot {
    std::string script;
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> renames;  // tmp -> final
};
namespace {

void runGnuplot(const std::vector<PendingPlot>& plots) {
    if (plots.empty()) return;
    // One gnuplot process for several scripts: starting gnuplot (fonts,
    // cairo) costs more than drawing one plot. The kept scripts name their
    // files relative to their own folder (`gnuplot x.gp` there redraws
    // x.png); this driver enters each folder and draws into x.png.tmp,
    // renamed into place once every plot of the batch is drawn.
    std::ostringstream drv;
    for (const auto& p : plots) {
        const fs::path script(p.script);
        drv << "cd '" << fs::absolute(script.parent_path()).string() << "'\noutfile = '" << script.stem().string()
            << ".png.tmp'\nload '" << script.filename().string() << "'\n";
    }
    const std::string driver = plots.front().script + ".driver.tmp";
    writeFileAtomic(driver, drv.str());
    const std::string cmd = "gnuplot \"" + driver + "\" 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) {
        fs::remove(driver);
        throw std::runtime_error("cannot start gnuplot (is gnuplot-nox installed?)");
    }
    std::string out;
    char buf[512];
    while (fgets(buf, sizeof buf, p)) out += buf;
    const int rc = pclose(p);
    fs::remove(driver);
    if (rc != 0 || !out.empty())
        throw std::runtime_error("gnuplot failed on " + plots.front().script +
                                 (plots.size() > 1 ? " (or the " + std::to_string(plots.size() - 1) + " after it)" : "") +
                                 ": " + out);
    for (const auto& pl : plots)
        for (const auto& [from, to] : pl.renames) fs::rename(from, to);
}

// Plots issued on this thread while a PlotBatch is open wait for it.
thread_local std::vector<PendingPlot>* tlsBatch = nullptr;

void submitPlot(PendingPlot p) {
    if (tlsBatch) tlsBatch->push_back(std::move(p));
    else runGnuplot({p});
}

// Writes dir/base.gp: `body` (settings and one plot command, file names
// relative to dir) drawn to base.png (the driver of runGnuplot sets
// `outfile` to a staging name; run by hand the script writes base.png).
void submitPlotScript(const std::string& dir, const std::string& base, const std::string& body) {
    const fs::path d(dir);
    const std::string script = (d / (base + ".gp")).string();
    writeFileAtomic(script, "# neckval plot: `gnuplot " + base + ".gp` in this folder redraws " + base +
                                ".png from " + base + ".dat\nreset\nif (!exists(\"outfile\")) outfile = '" + base +
                                ".png'\nset terminal pngcairo size " + std::to_string(kPlotWidth) + "," +
                                std::to_string(kPlotHeight) + " font 'DejaVu Sans,10'\nset output outfile\n" + body +
                                "\nunset output\nundefine outfile\n");
    submitPlot({script, {{d / (base + ".png.tmp"), d / (base + ".png")}}});
}

}  // namespace

PlotBatch::PlotBatch() : previous_(tlsBatch) { tlsBatch = &plots_; }
PlotBatch::~PlotBatch() { tlsBatch = previous_; }
void PlotBatch::draw() {
    tlsBatch = previous_;
    std::vector<PendingPlot> plots;
    plots.swap(plots_);
    runGnuplot(plots);
    tlsBatch = &plots_;
}

// One plot: time [ms] against channel (display unit), with optional
// reference and overlays; writes base.png and base.svg.
void plotChannel(const std::string& dir, const std::string& base, const std::string& title,
                 const std::string& ylabel, const std::vector<double>& t_s,
                 const std::vector<std::pair<std::string, std::vector<double>>>& curves,
                 const std::vector<double>* ref_t, const std::vector<double>* ref_y,
                 const std::string& ref_label, const std::vector<Overlay>& overlays,
                 const PlotExtras& extras) {
    const std::string dat = (fs::path(dir) / (base + ".dat")).string();
    {
        std::ostringstream os;
        os << "# time [ms]";
        for (const auto& c : curves) os << "  " << c.first;
        os << "\n";
        for (size_t k = 0; k < t_s.size(); ++k) {
            os << t_s[k] * 1e3;
            for (const auto& c : curves) os << ' ' << c.second[k];
            os << '\n';
        }
        os << "\n\n";  // index 1: the reference (possibly empty)
        if (ref_t)
            for (size_t k = 0; k < ref_t->size(); ++k) os << (*ref_t)[k] * 1e3 << ' ' << (*ref_y)[k] << '\n';
        else
            os << "nan nan\n";
        for (const auto& b : extras.bands) {  // index 2..: bands, then thin lines
            os << "\n\n";
            for (size_t k = 0; k < b.t.size(); ++k) os << b.t[k] * 1e3 << ' ' << b.lo[k] << ' ' << b.hi[k] << '\n';
        }
        for (const auto& l : extras.thin) {
            os << "\n\n";
            for (size_t k = 0; k < l.t.size(); ++k) os << l.t[k] * 1e3 << ' ' << l.y[k] << '\n';
        }
        for (const auto& b : extras.iso_corridors) {
            os << "\n\n";
            for (size_t k = 0; k < b.t.size(); ++k) os << b.t[k] * 1e3 << ' ' << b.lo[k] << ' ' << b.hi[k] << '\n';
        }
        writeFileAtomic(dat, os.str());
    }
    const std::string datRel = "'" + base + ".dat'";
    std::ostringstream gp;
    gp << "set datafile commentschars '#'\n"
       << "set grid lc rgb '#dddddd'\nset key outside below horizontal maxcols 3 font ',8' samplen 3.5\n"
       << "set xlabel 'time [ms]'\nset ylabel \"" << gnuplotEscape(ylabel) << "\" noenhanced\n";
    {
        // A constant curve (e.g. a locked joint's zero) gives gnuplot an
        // empty y range, which it warns about: give it one.
        double lo = INFINITY, hi = -INFINITY;
        for (const auto& c : curves)
            for (double y : c.second) {
                lo = std::min(lo, y);
                hi = std::max(hi, y);
            }
        if (ref_y)
            for (double y : *ref_y) {
                lo = std::min(lo, y);
                hi = std::max(hi, y);
            }
        for (const auto& b : extras.bands)
            for (size_t k = 0; k < b.t.size(); ++k) {
                lo = std::min(lo, b.lo[k]);
                hi = std::max(hi, b.hi[k]);
            }
        for (const auto& l : extras.thin)
            for (double y : l.y) {
                lo = std::min(lo, y);
                hi = std::max(hi, y);
            }
        const double dlo = lo, dhi = hi;
        for (const auto& o : overlays) {
            lo = std::min(lo, o.y0);
            hi = std::max(hi, o.y1);
        }
        if (std::isfinite(lo) && hi - lo < 1e-12 * std::max(1.0, std::abs(hi)))
            gp << "set yrange [" << lo - 1 << ":" << hi + 1 << "]\n";
        else if (std::isfinite(lo) && (lo < dlo || hi > dhi)) {
            // gnuplot objects do not autoscale: widen the view to show targets.
            const double m = 0.05 * (hi - lo);
            gp << "set yrange [" << lo - m << ":" << hi + m << "]\n";
        }
    }
    gp << "set title \"" << gnuplotEscape(title)
       << (extras.score_label.empty() ? "" : "\\n" + gnuplotEscape(extras.score_label)) << "\" noenhanced\n";
    int obj = 1;
    if (extras.interval_t1 > extras.interval_t0 && !t_s.empty()) {
        // Grey where the score does not look (before and after the interval).
        const double a = extras.interval_t0 * 1e3, b = extras.interval_t1 * 1e3;
        const double first = t_s.front() * 1e3, last = t_s.back() * 1e3;
        if (a > first)
            gp << "set object " << obj++ << " rect from " << first << ", graph 0 to " << a
               << ", graph 1 fc rgb '#e0e0e0' fs solid 0.6 noborder behind\n";
        if (b < last)
            gp << "set object " << obj++ << " rect from " << b << ", graph 0 to " << last
               << ", graph 1 fc rgb '#e0e0e0' fs solid 0.6 noborder behind\n";
        gp << "set label " << obj++ << " \"scored " << a << "-" << b << " ms\" at " << b
           << ", graph 0.04 right offset -0.5,0 font ',9' tc rgb '#616161' noenhanced front\n";
    }
    // A label sits above its box's top-left corner; labels whose corners
    // nearly coincide (boxes sharing a level and starting close in time, as
    // the 572.7(c) pulse's rise, dwell and fall) go one line lower each.
    double yMax = 0;
    for (const auto& o : overlays) yMax = std::max({yMax, std::abs(o.y0), std::abs(o.y1)});
    const double xSpan = t_s.empty() ? 0 : (t_s.back() - t_s.front()) * 1e3;
    for (size_t i = 0; i < overlays.size(); ++i) {
        const auto& o = overlays[i];
        int below = 0;
        for (size_t j = 0; j < i; ++j)
            below += std::abs(overlays[j].y1 - o.y1) <= 0.03 * yMax && std::abs(overlays[j].x0 - o.x0) < 0.4 * xSpan;
        gp << "set object " << obj++ << " rect from " << o.x0 << "," << o.y0 << " to " << o.x1 << ","
           << o.y1 << " fc rgb '" << (o.pass ? "#2e7d32" : "#c62828")
           << "' fs transparent solid 0.18 border lc rgb '" << (o.pass ? "#2e7d32" : "#c62828") << "'\n";
        gp << "set label " << obj << " \"" << gnuplotEscape(o.label + (o.pass ? "  PASS" : "  FAIL"))
           << "\" at " << o.x0 << "," << o.y1 << " left offset 0.3," << 0.6 - 1.1 * below << " font ',9' tc rgb '"
           << (o.pass ? "#1b5e20" : "#b71c1c") << "' noenhanced front\n";
    }
    std::ostringstream plot;
    plot << "plot ";
    const int bandIdx = 2, thinIdx = bandIdx + static_cast<int>(extras.bands.size());
    const int isoIdx = thinIdx + static_cast<int>(extras.thin.size());
    // ISO/TS 18571 corridors first (lightest), then the case's corridors,
    // widest first (an envelope painted after a +/-1 SD band hid it).
    const char* isoColours[] = {"#f1f8e9", "#c5e1a5"};
    for (size_t b = 0; b < extras.iso_corridors.size(); ++b)
        plot << datRel << " index " << isoIdx + static_cast<int>(b) << " using 1:2:3 with filledcurves fc rgb '"
             << isoColours[b % 2] << "' fs solid 1.0 noborder title \"" << gnuplotEscape(extras.iso_corridors[b].label)
             << "\" noenhanced, ";
    std::vector<size_t> bandOrder(extras.bands.size());
    for (size_t b = 0; b < bandOrder.size(); ++b) bandOrder[b] = b;
    auto width = [&](size_t b) {
        double w = 0;
        for (size_t k = 0; k < extras.bands[b].t.size(); ++k) w += extras.bands[b].hi[k] - extras.bands[b].lo[k];
        return w;
    };
    std::stable_sort(bandOrder.begin(), bandOrder.end(), [&](size_t a, size_t b) { return width(a) > width(b); });
    const char* bandColours[] = {"#bbdefb", "#ffb74d", "#ce93d8"};
    for (size_t o = 0; o < bandOrder.size(); ++o) {
        const size_t b = bandOrder[o];
        plot << datRel << " index " << bandIdx + static_cast<int>(b) << " using 1:2:3 with filledcurves fc rgb '"
             << bandColours[o % 3] << "' fs transparent solid " << (o ? 0.45 : 0.6) << " border lc rgb '"
             << bandColours[o % 3] << "' title \"" << gnuplotEscape(extras.bands[b].label) << "\" noenhanced, ";
    }
    for (size_t l = 0; l < extras.thin.size(); ++l)
        plot << datRel << " index " << thinIdx + static_cast<int>(l) << " using 1:2 with lines lw 1 lc rgb '#9e9e9e' title \""
             << (l == 0 ? gnuplotEscape(extras.thin_label) : std::string()) << "\" noenhanced, ";
    // Ten hues told apart at a glance (the "Tableau 10" qualitative set):
    // the earlier set had three blues and a blue-grey, which 14 NBDL
    // variants on one plot made indistinguishable.
    const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                             "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
    // The reference first, so the simulated curves are drawn over it (a noisy
    // reference drawn last hid the fits beneath it).
    if (ref_t)
        plot << datRel << " index 1 using 1:2 with lines lw 2 dt 2 lc rgb '#000000' title \""
             << gnuplotEscape(ref_label) << "\" noenhanced" << (curves.empty() ? "" : ", ");
    // Many curves (a parameter study): ten colours, then a new dash pattern.
    for (size_t c = 0; c < curves.size(); ++c)
        plot << (c ? ", " : "") << datRel << " index 0 using 1:" << c + 2 << " with lines lw "
             << (curves.size() == 1 || (c == 0 && extras.emphasise_first) ? 2.5 : 1.5) << " dt " << 1 + (c / 10) % 5 << " lc rgb '" << colours[c % 10]
             << "' title \"" << gnuplotEscape(curves[c].first) << "\" noenhanced";
    // Make sure the overlays are inside the view.
    submitPlotScript(dir, base, gp.str() + plot.str());
}

void plotXY(const std::string& dir, const std::string& base, const std::string& title, const std::string& xlabel,
            const std::string& ylabel, const std::vector<PlotLine>& curves, const std::vector<PlotLine>& thin) {
    const std::string dat = (fs::path(dir) / (base + ".dat")).string();
    const std::string datRel = "'" + base + ".dat'";
    std::ostringstream os;
    int blocks = 0;
    for (const auto* set : {&thin, &curves})
        for (const auto& c : *set) {
            if (blocks++) os << "\n\n";
            for (size_t k = 0; k < c.t.size(); ++k) os << c.t[k] << ' ' << c.y[k] << '\n';
        }
    writeFileAtomic(dat, os.str());
    std::ostringstream plot;
    plot << "plot ";
    int idx = 0;
    for (size_t k = 0; k < thin.size(); ++k, ++idx)
        plot << (idx ? ", " : "") << datRel << " index " << idx << " using 1:2 with lines lw 1 lc rgb '#9e9e9e' title \""
             << (k == 0 ? std::to_string(thin.size()) + " measured runs" : "") << "\" noenhanced";
    const char* colours[] = {"#1565c0", "#000000", "#ef6c00"};
    for (size_t k = 0; k < curves.size(); ++k, ++idx)
        plot << (idx ? ", " : "") << datRel << " index " << idx << " using 1:2 with lines lw 2 " << (k ? "dt 2 " : "")
             << "lc rgb '" << colours[k % 3] << "' title \"" << gnuplotEscape(curves[k].label) << "\" noenhanced";
    const std::string head = "set grid lc rgb '#dddddd'\nset key outside below horizontal maxcols 3 font ',8' samplen 2\nset xlabel \"" + gnuplotEscape(xlabel) +
                             "\" noenhanced\nset ylabel \"" + gnuplotEscape(ylabel) + "\" noenhanced\nset title \"" +
                             gnuplotEscape(title) + "\" noenhanced\n";
    submitPlotScript(dir, base, head + plot.str());
}

}  // namespace neckval
