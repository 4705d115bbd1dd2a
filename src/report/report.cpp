// A case's report files: result.json, series.csv, and a plot per channel,
// x-y plot and variant (pages.cpp writes the HTML around them).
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

namespace {

std::vector<Overlay> overlaysFor(const CaseSpec& cs, const VariantResult& v, const std::string& channel) {
    std::vector<Overlay> out;
    for (size_t i = 0; i < cs.requirements.size(); ++i) {
        const RequirementSpec& r = cs.requirements[i];
        if (r.channel != channel) continue;
        // A requirement may apply to some variants only: match by id.
        const RequirementResult* found = nullptr;
        for (const auto& q : v.requirements)
            if (q.id == r.id) found = &q;
        if (!found) continue;
        // The box is the kind's (pipeline/requirements.h).
        if (const auto box = findRequirementCheck(r.kind).box(r, *found, cs, v.series))
            out.push_back({box->t0, box->t1, box->y0, box->y1, box->label, found->pass});
    }
    return out;
}

}  // namespace

namespace {
// An x-y plot's files: "xy_" + its name, so that an x-y plot named like a
// channel (NBDL's head_lag) cannot overwrite that channel's plot.
std::string xyPlotBase(const XYPlotSpec& xp) { return "xy_" + xp.name; }
}  // namespace

CaseReportFiles writeCaseReport(const CaseResult& r, const std::string& dir, int jobs) {
    const CaseSpec& cs = r.spec;
    CaseReportFiles files;
    files.case_id = cs.id;
    const fs::path caseDir = fs::path(dir) / cs.id;
    fs::create_directories(caseDir);
    // Variants are plotted on `jobs` threads (gnuplot dominates a run's
    // wall time); each writes its own folder, the plot list keeps its order.
    std::vector<std::vector<std::string>> vplots(r.variants.size());
    parallelFor(r.variants.size(), jobs, [&](size_t i) {
        const VariantResult& v = r.variants[i];
        if (!v.ok) return;
        PlotBatch batch;  // this variant's plots: one gnuplot process
        const fs::path vd = caseDir / safeName(v.variant);
        fs::create_directories(vd);
        std::vector<CsvOutColumn> cols{{"time", "s", &v.series.t}};
        for (const auto& c : v.series.channels) cols.push_back({c.name, c.unit, &c.values});
        std::vector<std::string> head{"simulated by neckval: case " + cs.id + ", variant " + safeName(v.variant)};
        if (!r.has_reference) head.push_back("no reference time series, not scored: " + cs.reference.label);
        writeCsvAtomic((vd / "series.csv").string(), head, cols);
        for (const auto& ch : cs.channels) {
            std::vector<double> y;
            for (double x : v.series.get(ch.name).values) y.push_back(toDisplay(x, ch.unit));
            std::vector<double> rt, ry;
            const bool withRef = ch.compare && r.has_reference && r.reference.has(ch.name);
            if (withRef) {
                rt = r.reference.time();
                for (double x : r.reference.column(ch.name).values) ry.push_back(toDisplay(x, ch.unit));
            }
            const std::string title = cs.id + " [" + safeName(v.variant) + "]: " + ch.name;
            PlotExtras extras;
            for (const auto& sc : v.scores)
                if (sc.channel == ch.name) {
                    extras.score_label = fmt::format(
                        "ISO/TS 18571 R {:.3f} ({}): Z {:.3f}, E_P {:.3f}, E_M {:.3f}, E_S {:.3f}; shift {:+.1f} ms",
                        sc.iso.total, sc.iso.grade, sc.iso.corridor, sc.iso.phase, sc.iso.magnitude, sc.iso.slope,
                        sc.iso.shift_s * 1e3);
                    extras.interval_t0 = cs.scoring.t_start;
                    extras.interval_t1 = std::min(cs.scoring.t_end, cs.sim.t_end);
                }
            if (withRef && !extras.score_label.empty()) {
                // The corridors of the Z sub-score: reference +/- a0 and b0
                // times its largest magnitude in the scoring interval.
                const Iso18571Settings iso;
                double peak = 0;
                for (size_t k = 0; k < rt.size(); ++k)
                    if (rt[k] >= extras.interval_t0 - 1e-12 && rt[k] <= extras.interval_t1 + 1e-12)
                        peak = std::max(peak, std::abs(ry[k]));
                for (const double w : {iso.b0, iso.a0}) {
                    PlotBand b{fmt::format("ISO {} corridor (+/-{:g} % of peak |ref|)", w == iso.a0 ? "inner" : "outer",
                                           100 * w),
                               {},
                               {},
                               {}};
                    for (size_t k = 0; k < rt.size(); ++k)
                        if (rt[k] >= extras.interval_t0 - 1e-12 && rt[k] <= extras.interval_t1 + 1e-12) {
                            b.t.push_back(rt[k]);
                            b.lo.push_back(ry[k] - w * peak);
                            b.hi.push_back(ry[k] + w * peak);
                        }
                    extras.iso_corridors.push_back(b);
                }
            }
            for (size_t k = 0; k < r.corridors.size(); ++k) {
                const CsvTable& ct = r.corridors[k];
                if (!ct.has(ch.name + "_lower") || !ct.has(ch.name + "_upper")) continue;
                PlotBand b{cs.reference.corridors[k].method, ct.time(), {}, {}};
                for (double x : ct.column(ch.name + "_lower").values) b.lo.push_back(toDisplay(x, ch.unit));
                for (double x : ct.column(ch.name + "_upper").values) b.hi.push_back(toDisplay(x, ch.unit));
                extras.bands.push_back(b);
            }
            for (size_t k = 0; k < r.runs.size(); ++k) {
                if (!r.runs[k].has(ch.name)) continue;
                PlotLine l{fs::path(cs.reference.runs[k]).stem().string(), r.runs[k].time(), {}};
                for (double x : r.runs[k].column(ch.name).values) l.y.push_back(toDisplay(x, ch.unit));
                extras.thin.push_back(l);
            }
            if (!extras.thin.empty()) extras.thin_label = std::to_string(extras.thin.size()) + " measured runs";
            plotChannel(vd.string(), ch.name, title, ch.name + " [" + ch.unit + "]", v.series.t,
                        {{"simulation (" + safeName(v.variant) + ")", y}}, withRef ? &rt : nullptr,
                        withRef ? &ry : nullptr, cs.reference.label, overlaysFor(cs, v, ch.name), extras);
            vplots[i].push_back((fs::path(cs.id) / safeName(v.variant) / (ch.name + ".png")).string());
        }
        for (const auto& xp : cs.xy_plots) {
            const ChannelSpec& cx = channelOf(cs, xp.x);
            const ChannelSpec& cy = channelOf(cs, xp.y);
            auto line = [&](const std::string& label, const std::vector<double>& xs, const std::vector<double>& ys) {
                PlotLine l{label, {}, {}};
                for (size_t k = 0; k < xs.size(); ++k) {
                    l.t.push_back(toDisplay(xs[k], cx.unit));
                    l.y.push_back(toDisplay(ys[k], cy.unit));
                }
                return l;
            };
            std::vector<PlotLine> curves{line("simulation (" + safeName(v.variant) + ")", v.series.get(xp.x).values,
                                              v.series.get(xp.y).values)};
            if (r.has_reference && r.reference.has(xp.x) && r.reference.has(xp.y))
                curves.push_back(line(cs.reference.label, r.reference.column(xp.x).values, r.reference.column(xp.y).values));
            std::vector<PlotLine> thin;
            for (const auto& run : r.runs)
                if (run.has(xp.x) && run.has(xp.y)) thin.push_back(line("run", run.column(xp.x).values, run.column(xp.y).values));
            plotXY(vd.string(), xyPlotBase(xp), xp.title.empty() ? cs.id + ": " + xp.y + " against " + xp.x : xp.title,
                   xp.x + " [" + cx.unit + "]", xp.y + " [" + cy.unit + "]", curves, thin);
            vplots[i].push_back((fs::path(cs.id) / safeName(v.variant) / (xyPlotBase(xp) + ".png")).string());
        }
        batch.draw();
    });
    for (auto& vp : vplots) files.plots.insert(files.plots.end(), vp.begin(), vp.end());
    // All variants of a case on one plot per channel (a parameter study at a glance).
    if (r.variants.size() > 1) {
        const fs::path ad = caseDir / "all-variants";
        fs::create_directories(ad);
        PlotBatch batch;
        for (const auto& ch : cs.channels) {
            std::vector<std::pair<std::string, std::vector<double>>> curves;
            const std::vector<double>* t = nullptr;
            bool firstIsDefault = false;
            for (const VariantResult* vp : variantsDefaultFirst(r)) {  // the default first: the first colour, marked
                const VariantResult& v = *vp;
                if (!v.ok) continue;
                std::vector<double> y;
                for (double x : v.series.get(ch.name).values) y.push_back(toDisplay(x, ch.unit));
                if (curves.empty()) firstIsDefault = isDefaultVariant(cs, v.variant);
                curves.push_back({variantLabel(cs, v.variant), y});
                t = &v.series.t;
            }
            if (!t) continue;
            // The variants against the data: the reference, where the case has one for this channel.
            std::vector<double> rt, ry;
            const bool withRef = ch.compare && r.has_reference && r.reference.has(ch.name);
            if (withRef) {
                rt = r.reference.time();
                for (double x : r.reference.column(ch.name).values) ry.push_back(toDisplay(x, ch.unit));
            }
            PlotExtras extras;
            extras.emphasise_first = firstIsDefault;
            plotChannel(ad.string(), ch.name, cs.id + ": " + ch.name + ", all variants",
                        ch.name + " [" + ch.unit + "]", *t, curves, withRef ? &rt : nullptr, withRef ? &ry : nullptr,
                        cs.reference.label, {}, extras);
            files.plots.push_back((fs::path(cs.id) / "all-variants" / (ch.name + ".png")).string());
        }
        batch.draw();
    }
    writeFileAtomic((caseDir / "result.json").string(), makeResultJson(r).dump(2) + "\n");
    return files;
}

void writeReport(const std::vector<CaseResult>& results, const std::string& dir, RunSummary summary,
                 const std::function<void(const std::string&)>& progress) {
    const fs::path target = reportDirPath(dir);
    const fs::path staging = reportStagingPath(target.string());
    // io/interrupt.h: an interrupt waits for this lock, the writer sees the
    // flag between files and drops its staging folder; the swap itself runs
    // under an flock of DIR's parent, so concurrent runs swap in turn.
    std::error_code ex;
    if (fs::exists(target, ex) && !fs::is_directory(target, ex))
        throw std::runtime_error(target.string() + ": exists and is not a folder; expected a report folder for --out");
    std::lock_guard<std::mutex> writing(reportMutex());
    try {
        throwIfInterrupted();
        if (fs::is_directory(target.parent_path(), ex)) {
            const SwapLock cleaning(target.string());
            for (const auto& line : cleanStaleStaging(target.string())) std::cerr << "neckval: " << line << "\n";
        }
        fs::remove_all(staging);
        fs::create_directories(staging);
        summary.cases.clear();
        // Cases side by side (each plots its variants on `jobs` threads too),
        // the one with most variants first; each writes its own folder.
        std::vector<size_t> order(results.size());
        for (size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::stable_sort(order.begin(), order.end(),
                         [&](size_t a, size_t b) { return results[a].variants.size() > results[b].variants.size(); });
        std::mutex progressMu;
        parallelFor(order.size(), summary.jobs, [&](size_t o) {
            const CaseResult& r = results[order[o]];
            throwIfInterrupted();
            if (progress) {
                const std::lock_guard<std::mutex> lock(progressMu);
                progress("writing report for " + r.spec.id);
            }
            writeCaseReport(r, staging.string(), summary.jobs);
        });
        for (const auto& r : results) {
            throwIfInterrupted();
            if (summary.per_case) summary.per_case(r, (staging / r.spec.id).string());
            summary.cases.push_back(&r);
        }
        for (const auto& r : results) writeCasePages(r, summary, staging.string());
        writeIndexHtml(summary, staging.string());
        throwIfInterrupted();
        const SwapLock swap(target.string());
        const fs::path old = target.string() + ".old." + std::to_string(::getpid());
        const bool hadPrevious = fs::exists(target);
        if (hadPrevious) fs::rename(target, old);
        std::error_code rc;
        fs::rename(staging, target, rc);
        if (rc) {
            if (hadPrevious) fs::rename(old, target, rc);
            throw std::runtime_error(target.string() + ": cannot move the new report into place; previous report left intact");
        }
        markReportSwapped();
        std::error_code ec;
        fs::remove_all(old, ec);
    } catch (...) {
        std::error_code ec;
        fs::remove_all(staging, ec);
        if (interruptRequested()) throw Interrupted("interrupted while writing " + target.string());
        throw;
    }
}

}  // namespace neckval
