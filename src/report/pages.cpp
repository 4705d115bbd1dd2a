// The report's HTML pages: the index (verdicts first), one page per case,
// one page per plot. Plain HTML and CSS, no script: a page reads the same in
// any browser and in a test that loads it (tests/robustness/test_browser_report).
#include <unistd.h>

#include <algorithm>
#include <map>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/atomic_file.h"
#include "io/units.h"
#include "io/version.h"
#include "pipeline/run_scores.h"
#include "pipeline/verdict.h"
#include "report/report.h"
#include "report/report_util.h"
#include "score/iso18571.h"
#include "score/metrics.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace neckval {

namespace {

std::string esc(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '<') o += "&lt;";
        else if (c == '>') o += "&gt;";
        else if (c == '&') o += "&amp;";
        else if (c == '"') o += "&quot;";
        else o += c;
    }
    return o;
}

// A number for a page: `digits` significant (g) or fixed decimals (f).
std::string num(double v, const char* spec = "{:.3g}") {
    if (!std::isfinite(v)) return "&ndash;";
    return fmt::format(fmt::runtime(spec), v);
}

std::string badge(const std::string& kind) {
    return "<span class=\"prov prov-" + esc(kind) + "\">" + esc(kind) + "</span>";
}

using report_detail::isDefaultVariant;
using report_detail::safeName;
using report_detail::variantsDefaultFirst;

// Beside the name (or a number) of the case's default variant ([case]
// default_variant); `sep` " " lets a squeezed table cell wrap it under.
std::string defaultMark(const CaseSpec& cs, const std::string& variant, const char* sep = "&nbsp;") {
    return isDefaultVariant(cs, variant) ? sep + std::string("<span class=\"default-variant\">(default)</span>") : "";
}
double toDisplay(double si, const std::string& unit) { return si / parseUnit(unit).to_si; }

const char* kStyle =
    "<style>body{font-family:'DejaVu Sans',sans-serif;max-width:1460px;margin:1.5em auto;padding:0 1em;color:#222}"
    "table{border-collapse:collapse;margin:0.5em 0 1.2em}td,th{border:1px solid #ccc;padding:3px 7px;font-size:0.9em;"
    "vertical-align:top}th{background:#f3f3f3;text-align:left}"
    ".pass{background:#e8f5e9}.fail{background:#ffcdd2;font-weight:bold}.FAILED{background:#e53935;color:#fff;"
    "font-weight:bold}.self-check{background:#fff3e0}.scored{background:#e3f2fd}.unscored{background:#f5f5f5}"
    ".calibration{background:#f5f5f5;color:#555}.informational{background:#fafafa;color:#555}"
    ".excellent{background:#c8e6c9}.good{background:#e8f5e9}.fair{background:#fff8e1}.poor{background:#ffebee}"
    ".prov{font-size:0.75em;padding:1px 5px;border-radius:3px;background:#eee;white-space:nowrap}.nowrap{white-space:nowrap}"
    ".prov-measured{background:#c8e6c9}.prov-published{background:#bbdefb}.prov-model_result{background:#ffe0b2}"
    ".prov-reconstructed{background:#ffcdd2}.prov-assumed{background:#f8bbd0}.prov-calibrated{background:#d1c4e9}"
    ".plots{display:flex;flex-wrap:wrap;gap:8px}.plots img{border:1px solid #ddd}"
    "footer{margin-top:2em;border-top:1px solid #ccc;padding-top:0.5em;font-size:0.8em;color:#555}"
    "small{color:#555}.default-variant{font-weight:bold;color:#1a237e;white-space:nowrap}</style>";

std::string pageHead(const std::string& title) {
    return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + esc(title) + "</title>\n" +
           kStyle + "</head><body>\n";
}

// Who made the page, from what, when: a result must say which code made it.
std::string footer() {
    std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    return "<footer>neckval " + esc(versionString()) + ", git " + esc(gitCommit()) + "; written " + date + " on " +
           esc(hostName()) + "; command: <code>" + esc(commandLine()) + "</code></footer>\n</body></html>\n";
}

std::string statusCell(const Verdict& v) {
    return "<td class=\"" + esc(v.status) + "\">" + esc(describeVerdictStatus(v.status)) + "</td>";
}

std::string requirementsCell(int pass, int total, const char* cls) {
    if (!total) return "<td>&ndash;</td>";
    return fmt::format("<td class=\"{}\">{} / {}</td>", pass == total ? cls : "fail", pass, total);
}

std::string regressionOf(const RunSummary& s, const std::string& id) {
    const auto it = s.regression.find(id);
    return it == s.regression.end() ? "not checked" : it->second;
}

std::string rCell(const Verdict& v) {
    if (!v.scored) return "<td>&ndash;</td><td>&ndash;</td>";
    return fmt::format("<td class=\"{}\">{:.3f}</td><td class=\"{}\">{:.3f} <small>{}</small></td>",
                       esc(gradeIso18571(v.mean_r)), v.mean_r, esc(gradeIso18571(v.worst_r)), v.worst_r,
                       esc(v.worst_channel));
}

const char* kVerdictHeader =
    "<tr><th>variant</th><th>reference</th><th>verdict</th><th>mean R</th><th>worst R</th><th>gating</th>"
    "<th>calibration (by construction)</th><th>informational</th><th>regression</th><th>why</th></tr>\n";

std::string verdictRow(const CaseResult& c, const VariantResult& v, const RunSummary& s, const std::string& link) {
    const Verdict d = calcVerdict(c, v);
    std::ostringstream h;
    h << "<tr><td><a href=\"" << esc(link) << "\">" << esc(safeName(v.variant)) << "</a>" << defaultMark(c.spec, v.variant)
      << "</td><td>"
      << esc(d.reference_kind) << "</td>" << statusCell(d) << rCell(d)
      << requirementsCell(d.gating_pass, d.gating_total, "pass")
      << (d.calibration_total ? fmt::format("<td class=\"calibration\">{} met of {}</td>", d.calibration_met,
                                            d.calibration_total)
                              : std::string("<td>&ndash;</td>"))
      << (d.informational_total ? fmt::format("<td class=\"informational\">{} / {}</td>", d.informational_pass,
                                              d.informational_total)
                                : std::string("<td>&ndash;</td>"))
      << "<td>" << esc(regressionOf(s, c.spec.id)) << "</td><td>" << esc(d.why) << "</td></tr>\n";
    return h.str();
}

// "mean (min-max), n" of a channel's per-run R.
std::string runRange(const std::vector<RunChannelScore>& scores, const std::string& channel) {
    double sum = 0, lo = HUGE_VAL, hi = -HUGE_VAL;
    int n = 0;
    for (const auto& s : scores)
        if (s.channel == channel) sum += s.r, lo = std::min(lo, s.r), hi = std::max(hi, s.r), ++n;
    if (!n) return "&ndash;";
    return fmt::format("{:.3f} <small>({:.2f}&ndash;{:.2f}, {} runs)</small>", sum / n, lo, hi, n);
}

// The model beside the human ceiling (pipeline/run_scores.h), per channel.
void writeCeilingTable(std::ostringstream& h, const CaseResult& c, const VariantResult& v) {
    const std::vector<RunChannelScore> own = flattenRunScores(v.own_input_scores);
    h << "<table><tr><th>channel</th><th>model vs mean: R</th><th>model vs each run: R</th>"
      << (own.empty() ? "" : "<th>model driven by each run's own T1 input, vs that run: R</th>")
      << "<th>human ceiling: each run vs the mean of the others, R</th></tr>\n";
    for (const auto& sc : v.scores)
        h << "<tr><td>" << esc(sc.channel) << "</td><td>" << num(sc.iso.total, "{:.3f}") << "</td><td>"
          << runRange(v.run_scores, sc.channel) << "</td>"
          << (own.empty() ? "" : "<td>" + runRange(own, sc.channel) + "</td>") << "<td>"
          << runRange(c.ceiling, sc.channel) << "</td></tr>\n";
    h << "</table>\n";
    for (size_t k = 0; k < v.own_input_failures.size(); ++k)
        if (!v.own_input_failures[k].empty())
            h << "<p class=\"fail\">Driven by run " << esc(runNames(c.spec)[k]) << "'s input: FAILED: "
              << esc(v.own_input_failures[k]) << "</p>\n";
}

// Our ISO/TS 18571 beside a peer model's published one (pipeline/peer_scores.h),
// per channel, on the peer's window, and ours on the case's interval.
void writePeerTable(std::ostringstream& h, const VariantResult& v) {
    const PeerComparison& first = v.peer_scores.front();
    h << "<p>Beside a peer model: <b>" << esc(first.peer) << "</b> <span class=\"badge\">" << esc(first.origin.kind)
      << "</span> &mdash; " << esc(first.label) << " <small>(" << esc(first.origin.source)
      << ")</small>. Both on the peer's window, 0 to 1.2 x the time of the reference's absolute peak; "
         "R (Z, E<sub>P</sub>, E<sub>M</sub>, E<sub>S</sub>).</p>\n<table><tr><th>channel</th><th>data</th>"
         "<th>window [ms]</th><th>neckval R</th><th>neckval Z / E<sub>P</sub> / E<sub>M</sub> / E<sub>S</sub></th>"
         "<th>peer R (published)</th><th>peer Z / E<sub>P</sub> / E<sub>M</sub> / E<sub>S</sub></th><th>better</th>"
         "<th>neckval R, case interval</th></tr>\n";
    int ours = 0;
    for (const auto& c : v.peer_scores) {
        const auto& o = c.ours;
        const auto& t = c.theirs;
        double caseR = std::nan("");
        for (const auto& sc : v.scores)
            if (sc.channel == c.channel) caseR = sc.iso.total;
        ours += c.better == "neckval";
        h << "<tr><td>" << esc(c.channel) << "</td><td>" << esc(c.data) << "</td><td>" << num(c.window_start * 1e3, "{:.0f}")
          << " .. " << num(c.window_end * 1e3, "{:.1f}") << "</td><td><b>" << num(o.total, "{:.3f}") << "</b></td><td>"
          << num(o.corridor, "{:.3f}") << " / " << num(o.phase, "{:.3f}") << " / " << num(o.magnitude, "{:.3f}") << " / "
          << num(o.slope, "{:.3f}") << "</td><td><b>" << num(t.total, "{:.3f}") << "</b></td><td>"
          << num(t.corridor, "{:.3f}") << " / " << num(t.phase, "{:.3f}") << " / " << num(t.magnitude, "{:.3f}") << " / "
          << num(t.slope, "{:.3f}") << "</td><td>" << esc(c.better) << "</td><td>" << num(caseR, "{:.3f}")
          << "</td></tr>\n";
    }
    h << "</table>\n<p>neckval's R is higher on " << ours << " of " << v.peer_scores.size() << " channels.</p>\n";
}

std::string channelPlotBase(const std::string& variant, const std::string& channel) {
    return safeName(variant) + "/" + channel;
}

// The peak of a channel: its value of largest magnitude, sign kept, in
// display units (NaN if absent or empty).
double peakOf(const Series& sr, const std::string& channel, const std::string& unit, const ScoringSettings& in) {
    for (const auto& c : sr.channels)
        if (c.name == channel && !c.values.empty())
            return toDisplay(findPeakIn(sr.t, c.values, in.t_start, in.t_end).value, unit);
    return NAN;
}

// A variant name a narrow table header may wrap after each underscore.
std::string breakable(const std::string& name) {
    std::string out;
    for (char ch : esc(name)) out += ch == '_' ? std::string("_<wbr>") : std::string(1, ch);
    return out;
}

// Cases of one series (NBDL frontal 8, 12, 15 g) side by side: per severity
// and compared channel the R of each variant beside the human ceiling, and
// the peaks of the series' channels against the measured runs' range.
void writeSeriesSummary(std::ostringstream& h, const RunSummary& s) {
    std::vector<std::string> names;
    for (const CaseResult* c : s.cases)
        if (!c->spec.series.empty() && std::find(names.begin(), names.end(), c->spec.series) == names.end())
            names.push_back(c->spec.series);
    for (const auto& name : names) {
        std::vector<const CaseResult*> cases;
        std::vector<std::string> variants;
        for (const CaseResult* c : s.cases)
            if (c->spec.series == name) cases.push_back(c);
        // Lowest severity first ("8 g" before "12 g": by the leading number).
        std::stable_sort(cases.begin(), cases.end(), [](const CaseResult* a, const CaseResult* b) {
            return std::atof(a->spec.severity.c_str()) < std::atof(b->spec.severity.c_str());
        });
        // The columns: the variants run at two severities or more (those the
        // series compares); a variant of one severity only is named below the
        // heading and shown on its case page (14 columns made the table
        // wider than the page).
        std::vector<std::string> all;                            // first-seen order
        std::map<std::string, std::vector<std::string>> at;      // variant -> its severities
        std::map<std::string, std::vector<std::string>> onlyAt;  // severity -> its one-severity variants
        for (const CaseResult* c : cases)
            for (const auto& v : c->variants) {
                auto& sev = at[safeName(v.variant)];
                if (sev.empty()) all.push_back(safeName(v.variant));
                sev.push_back(c->spec.severity);
            }
        for (const auto& vn : all) {
            if (at[vn].size() > 1 || cases.size() == 1)
                variants.push_back(vn);
            else
                onlyAt[at[vn].front()].push_back(vn);
        }
        h << "<h2>Severity series: " << esc(name) << "</h2>\n";
        if (!onlyAt.empty()) {
            h << "<p><small>Variants run at one severity only, on that case's page:";
            std::string sep = " ";
            for (const CaseResult* c : cases) {
                const auto it = onlyAt.find(c->spec.severity);
                if (it == onlyAt.end()) continue;
                h << sep << esc(c->spec.severity) << ": ";
                for (size_t k = 0; k < it->second.size(); ++k) h << (k ? ", " : "") << "<code>" << esc(it->second[k]) << "</code>";
                sep = "; ";
            }
            h << ".</small></p>\n";
        }
        h << "<table><tr><th>severity</th><th>channel</th>";
        for (const auto& vn : variants) h << "<th>R: " << breakable(vn) << "</th>";
        h << "<th>human ceiling R <small>(each run vs the others' mean: mean, range)</small></th></tr>\n";
        for (const CaseResult* c : cases) {
            const std::string link = "<a href=\"" + esc(c->spec.id) + "/index.html\">" + esc(c->spec.severity) + "</a>";
            if (!c->has_reference) {
                h << "<tr><td>" << link << "</td><td colspan=\"" << variants.size() + 2
                  << "\">no reference: " << esc(c->spec.reference.label) << "</td></tr>\n";
                continue;
            }
            for (const auto& ch : c->spec.channels) {
                if (!ch.compare) continue;
                h << "<tr><td>" << link << "</td><td>" << esc(ch.name) << "</td>";
                for (const auto& vn : variants) {
                    std::string cell = "&ndash;";
                    for (const auto& v : c->variants)
                        if (safeName(v.variant) == vn)
                            for (const auto& sc : v.scores)
                                if (sc.channel == ch.name)
                                    cell = "<span class=\"" + esc(sc.iso.grade) + "\">" + num(sc.iso.total, "{:.3f}") + "</span>" +
                                           defaultMark(c->spec, v.variant, " ");
                    h << "<td>" << cell << "</td>";
                }
                h << "<td class=\"nowrap\">" << runRange(c->ceiling, ch.name) << "</td></tr>\n";
            }
        }
        h << "</table>\n<table><tr><th>severity</th><th>peak</th>";
        for (const auto& vn : variants) h << "<th>" << breakable(vn) << "</th>";
        h << "<th>measured runs' peaks (lowest to highest)</th></tr>\n<tr><td colspan=\"99\"><small>peak: the value of "
             "largest magnitude in the scoring interval, sign kept; green inside the runs' range, red outside</small></td></tr>\n";
        for (const CaseResult* c : cases)
            for (const auto& chName : c->spec.series_peaks) {
                std::string unit;
                for (const auto& ch : c->spec.channels)
                    if (ch.name == chName) unit = ch.unit;
                h << "<tr><td>" << esc(c->spec.severity) << "</td><td>peak " << esc(chName) << " [" << esc(unit) << "]</td>";
                double lo = HUGE_VAL, hi = -HUGE_VAL;
                int n = 0;
                for (const auto& run : c->runs)
                    if (run.has(chName)) {
                        const double pk = toDisplay(findPeakIn(run.time(), run.column(chName).values, c->spec.scoring.t_start, c->spec.scoring.t_end).value, unit);
                        lo = std::min(lo, pk), hi = std::max(hi, pk), ++n;
                    }
                for (const auto& vn : variants) {
                    std::string cell = "&ndash;";
                    for (const auto& v : c->variants)
                        if (safeName(v.variant) == vn && v.ok) {
                            const double pk = peakOf(v.series, chName, unit, c->spec.scoring);
                            const bool inside = n && pk >= lo && pk <= hi;
                            cell = "<span class=\"" + std::string(n ? (inside ? "pass" : "fail") : "") + "\">" + num(pk, "{:.4g}") + "</span>" +
                                   defaultMark(c->spec, v.variant, " ");
                        }
                    h << "<td>" << cell << "</td>";
                }
                h << "<td class=\"nowrap\">" << (n ? fmt::format("{:.4g} to {:.4g}, {} runs", lo, hi, n) : std::string("no runs (blind)"))
                  << "</td></tr>\n";
            }
        h << "</table>\n";
    }
}

}  // namespace

void writeIndexHtml(const RunSummary& s, const std::string& dir) {
    std::ostringstream h;
    h << pageHead("neckval validation report");
    int variants = 0, failing = 0;
    // One line above the table: which cases fail their gating checks (or
    // could not run), so a person sees it on the first screen.
    std::string failingCases;
    for (const auto& f : s.failed_cases)
        failingCases += (failingCases.empty() ? "" : "; ") + fs::path(f.dir).filename().string() + " (could not be loaded)";
    for (const CaseResult* c : s.cases) {
        int n = 0, bad = 0;
        for (const auto& v : c->variants) {
            ++variants, ++n;
            const std::string st = calcVerdict(*c, v).status;
            if (st == "fail" || st == "FAILED") ++bad;
        }
        failing += bad;
        if (bad) failingCases += (failingCases.empty() ? "" : "; ") + fmt::format("{} ({} of {} variants)", c->spec.id, bad, n);
    }
    h << "<h1>neckval validation report</h1>\n<p class=\"" << (failingCases.empty() ? "pass" : "fail") << "\">"
      << (failingCases.empty() ? std::string("Every gating check passes.")
                               : "Gating checks fail or a simulation failed in: " + esc(failingCases) +
                                     ". The why column says which; cases without gating checks are scored or "
                                     "monitored only.")
      << "</p>\n"
      << "<table><tr><th>case</th>" << std::string(kVerdictHeader).substr(4);
    for (const auto& f : s.failed_cases)
        h << "<tr><td>" << esc(fs::path(f.dir).filename().string()) << "</td><td>&ndash;</td><td>&ndash;</td>"
          << "<td class=\"FAILED\">case FAILED to load</td><td colspan=\"7\">" << esc(f.error) << "</td></tr>\n";
    for (const CaseResult* c : s.cases)
        for (const VariantResult* v : variantsDefaultFirst(*c)) {
            const std::string link = c->spec.id + "/index.html#" + safeName(v->variant);
            h << "<tr><td><a href=\"" << esc(c->spec.id) << "/index.html\">" << esc(c->spec.id) << "</a></td>"
              << verdictRow(*c, *v, s, link).substr(4);
        }
    h << "</table>\n";
    h << fmt::format(
        "<p>{} case(s), {} variant(s); {} with failing gating checks or a failed simulation{}. Run on {} thread(s) in "
        "{:.1f} s.</p>\n",
        s.cases.size() + s.failed_cases.size(), variants, failing,
        s.failed_cases.empty() ? "" : fmt::format("; {} case folder(s) could not be loaded", s.failed_cases.size()),
        s.jobs, s.wall_seconds);
    h << "<p><b>How to read it.</b> <i>reference</i>: what the variant is compared with (measured data, a published "
         "value, another model's result, or its own output: a self-check). <i>gating</i>: independent checks that "
         "must pass. <i>calibration</i>: targets an input or parameter was tuned on; met by construction and never "
         "counted as a pass. <i>informational</i>: monitored (stated findings, assumed criteria, another "
         "population). R: ISO/TS 18571 (0.4 Z + 0.2 E<sub>P</sub> + 0.2 E<sub>M</sub> + 0.2 E<sub>S</sub>; "
         "excellent &gt; 0.94, good &gt; 0.80, fair &gt; 0.58, else poor), over each case's scoring interval. "
         "<i>regression</i>: this run against the case's stored baseline (expected.json).</p>\n";
    writeSeriesSummary(h, s);
    h << "<h2>Cases</h2>\n<ul>\n";
    for (const CaseResult* c : s.cases)
        h << "<li><a href=\"" << esc(c->spec.id) << "/index.html\">" << esc(c->spec.title) << "</a> <small>("
          << c->variants.size() << " variant(s)"
          << (c->spec.default_variant.empty() ? "" : "; default: " + esc(c->spec.default_variant))
          << "; reference: " << esc(c->spec.reference.label) << ")</small></li>\n";
    h << "</ul>\n"
      << footer();
    writeFileAtomic((fs::path(dir) / "index.html").string(), h.str());
}

// The [injury] outputs of every variant in one table (model predictions,
// informational), then what each channel was filtered with.
void writeInjuryTable(std::ostringstream& h, const CaseResult& r) {
    const InjurySpec& is = r.spec.injury;
    if (!is.present) return;
    const VariantResult* first = nullptr;
    for (const auto& v : r.variants)
        if (v.ok && v.injury.present) first = first ? first : &v;
    h << "<h2 id=\"injury\">Injury outputs <small>(model predictions, informational)</small></h2>\n";
    if (!first) {
        h << "<p>No variant ran.</p>\n";
        return;
    }
    // The peak names in the first variant's order (every variant has the same).
    std::vector<std::pair<std::string, std::string>> peaks;
    for (const auto& p : first->injury.neck) peaks.emplace_back(p.name, p.unit);
    auto label = [](const std::string& name) {
        if (name == "lateral_head_bent_left") return std::string("lateral M<sub>x</sub> &gt; 0 (head bent left)");
        if (name == "lateral_head_bent_right") return std::string("lateral M<sub>x</sub> &lt; 0 (head bent right)");
        return esc(name);
    };
    h << "<table><tr><th>variant</th>";
    if (first->injury.has_hic) h << "<th>HIC15<br><small>t1-t2 [ms]</small></th><th>HIC36<br><small>t1-t2 [ms]</small></th><th>peak resultant head acceleration [g]</th>";
    for (const auto& [name, unit] : peaks) h << "<th>upper neck " << label(name) << " [" << esc(unit) << "]<br><small>at [ms]</small></th>";
    if (first->injury.has_nij) h << "<th>N<sub>ij</sub> max<br><small>mode, at [ms]</small></th>";
    h << "</tr>\n";
    for (const VariantResult* vp : variantsDefaultFirst(r)) {
        const VariantResult& v = *vp;
        if (!v.ok || !v.injury.present) continue;
        const InjuryOutputs& io = v.injury;
        h << "<tr><td>" << esc(safeName(v.variant)) << defaultMark(r.spec, v.variant) << "</td>";
        if (io.has_hic)
            h << "<td>" << num(io.hic15.hic, "{:.3g}") << "<br><small class=\"nowrap\">" << num(io.hic15.t1 * 1e3, "{:.1f}") << "-"
              << num(io.hic15.t2 * 1e3, "{:.1f}") << "</small></td><td>" << num(io.hic36.hic, "{:.3g}") << "<br><small class=\"nowrap\">"
              << num(io.hic36.t1 * 1e3, "{:.1f}") << "-" << num(io.hic36.t2 * 1e3, "{:.1f}") << "</small></td><td>"
              << num(io.head_accel_peak_g, "{:.1f}") << " <small>at " << num(io.head_accel_peak_time * 1e3, "{:.1f}")
              << "</small></td>";
        for (const auto& p : io.neck)  // a maximum on the last sample is the run's end, not a peak
            if (p.value < 0.05)        // rounds to 0.0 N (N m): the load never takes this sense
                h << "<td>&asymp; 0</td>";
            else
                // One decimal in N and N m: {:.4g} printed 416.4 beside 322 and 5.584 in one column.
                h << "<td>" << num(p.value, "{:.1f}") << "<br><small>" << num(p.time * 1e3, "{:.1f}")
                  << (p.at_end ? " (end of run)" : "") << "</small></td>";
        if (io.has_nij)
            h << "<td>" << num(io.nij_max, "{:.3f}") << "<br><small>" << esc(io.nij_mode) << ", "
              << num(io.nij_time * 1e3, "{:.1f}") << "</small></td>";
        h << "</tr>\n";
    }
    h << "</table>\n<ul>";
    h << "<li>Not validation: no requirement reads these numbers. Signs SAE J211 upper neck: the load the neck applies "
         "to the head in head axes (x forward, y right, z down); tension, compression and shear are forces, flexion "
         "(M<sub>y</sub> &gt; 0) and extension moments about the occipital condyles"
      // An offset of 0 says nothing the sentence does not: "taken 0 mm from them" read as a defect.
      << (is.nij.empty() || is.condyle_offset == 0.0 ? ""
                                                     : fmt::format(" (the moment is taken {:g} mm from them)", is.condyle_offset * 1e3))
      << ". HIC from the resultant head cg acceleration in g over the whole run (windows at most 15 and 36 ms).</li>";
    if (first->injury.has_nij)
        h << "<li>N<sub>ij</sub> intercepts: " << esc(first->injury.intercept_set) << ". " << esc(is.nij_label) << "</li>";
    if (!is.note.empty()) h << "<li>" << esc(is.note) << "</li>";
    h << "</ul>\n<table><tr><th>used for</th><th>channel</th><th>filter (SAE J211-1 Table 1 / FMVSS 208 S6.6 class)</th></tr>\n";
    for (const auto& f : first->injury.filters)
        h << "<tr><td>" << esc(f.role == "head_accel" ? "HIC" : f.role == "nij" ? "Nij"
                                                                                : "peak " + f.role)
          << "</td><td>"
          << esc(f.channel) << "</td><td class=\"" << (f.applied ? "pass" : "informational") << "\">" << esc(f.note)
          << "</td></tr>\n";
    h << "</table>\n";
}

void writeCasePages(const CaseResult& r, const RunSummary& s, const std::string& dir) {
    const CaseSpec& cs = r.spec;
    const fs::path caseDir = fs::path(dir) / cs.id;
    std::ostringstream h;
    h << pageHead(cs.title);
    h << "<p><a href=\"../index.html\">&larr; all cases</a></p>\n<h1>" << esc(cs.title) << "</h1>\n";
    h << "<table>" << kVerdictHeader;
    for (const VariantResult* v : variantsDefaultFirst(r)) h << verdictRow(r, *v, s, "#" + safeName(v->variant));
    h << "</table>\n";
    h << "<p>" << esc(cs.description) << "</p>\n<p>Source: <code>" << esc(cs.seed) << "</code>; model <code>"
      << esc(cs.model_file) << "</code>; <a href=\"result.json\">result.json</a></p>\n<ul>"
      << "<li>Input <code>" << esc(cs.input.file) << "</code> column <code>" << esc(cs.input.column) << "</code> "
      << badge(cs.input.origin.kind) << " " << esc(cs.input.origin.source) << "<br><small>sign: "
      << esc(cs.input.sign_convention) << "</small></li>";
    for (const auto& x : cs.input.extra)
        h << "<li>Further input ("
          << esc(x.motion == "translation" ? fmt::format("translation along lab [{}]", fmt::join(x.axis, ", "))
                 : x.motion == "rotation"  ? fmt::format("turn about lab [{:.5g}] through the origin of {}", fmt::join(x.axis, ", "), x.pivot)
                                           : "pitch about lab y through the origin of " + x.pivot)
          << "; variants " << esc(x.variants.empty() ? std::string("all") : fmt::format("{}", fmt::join(x.variants, ", "))) << ") <code>"
          << esc(x.file) << "</code> column <code>" << esc(x.column) << "</code> " << badge(x.origin.kind) << " "
          << esc(x.origin.source) << "<br><small>sign: " << esc(x.sign_convention) << "</small></li>";
    if (!cs.input.held_body.empty())
        h << "<li>Held by the rig: <code>" << esc(cs.input.held_body) << "</code> (welded to the lab where it starts) "
          << badge(cs.input.held_origin.kind) << " " << esc(cs.input.held_origin.source) << "</li>";
    h << "<li>Reference: " << esc(cs.reference.label) << " " << badge(cs.reference.origin.kind) << " "
      << esc(cs.reference.origin.source) << "</li>";
    {
        const fs::path dj = caseDir / "diagnosis" / "diagnosis.json";
        std::error_code dec;
        if (fs::exists(dj, dec)) {
            std::string verdict = "see the page";
            try {
                std::ifstream in(dj);
                verdict = json::parse(in).at("verdict").at("text").get<std::string>();
            } catch (const std::exception&) {
            }
            h << "<li>Diagnosis: <a href=\"diagnosis/diagnosis.html\">" << esc(verdict) << "</a></li>";
        }
    }
    h << "</ul>\n";
    // Definitions: what each channel means and how it is scored.
    const std::string filter = cs.scoring.cfc ? fmt::format("CFC {} ({})", cs.scoring.cfc, cs.scoring.filter_variant)
                                              : std::string("none");
    h << "<h2>Channels</h2>\n<table><tr><th>channel</th><th>unit</th><th>sign convention and frame</th>"
         "<th>scored</th><th>filter</th><th>scoring interval</th></tr>\n";
    for (const auto& ch : cs.channels)
        h << "<tr><td>" << esc(ch.name) << "</td><td>" << esc(ch.unit) << "</td><td>" << esc(ch.convention)
          << "</td><td>" << (ch.compare && r.has_reference ? "yes" : "no") << "</td><td>"
          << (ch.compare && r.has_reference ? esc(filter) : "&ndash;") << "</td><td>"
          << (ch.compare && r.has_reference
                  ? fmt::format("{:g}-{:g} ms", cs.scoring.t_start * 1e3, std::min(cs.scoring.t_end, cs.sim.t_end) * 1e3)
                  : std::string("&ndash;"))
          << "</td></tr>\n";
    h << "</table>\n<p><small>ISO/TS 18571 settings: " << esc(describeIso18571Settings({}))
      << ". Simulation: " << esc(cs.sim.integrator) << ", accuracy " << num(cs.sim.accuracy) << ", output every "
      << num(cs.sim.output_dt * 1e3) << " ms to " << num(cs.sim.t_end * 1e3) << " ms.</small></p>\n";
    writeInjuryTable(h, r);
    // The model's parameters with their origins (the variants' changes below).
    h << "<h2>Model parameters <small>(" << esc(cs.model.id) << ")</small></h2>\n<table><tr><th>parameter</th>"
                                                                "<th>value</th><th>unit</th><th>origin</th><th>source</th></tr>\n";
    for (const auto& [name, p] : cs.model.params) {
        std::string vals;
        const std::string unit = p.unit.empty() ? p.si_unit : p.unit;
        double scale = 1;
        try {
            scale = parseUnit(unit).to_si;
        } catch (const std::exception&) {
        }
        for (double x : p.value) vals += (vals.empty() ? "" : ", ") + num(x / scale, "{:.5g}");
        if (p.of_time) vals += " <small>(" + esc(p.of_time->kind) + " in time)</small>";
        h << "<tr><td>" << esc(name) << "</td><td>" << vals << "</td><td>" << esc(unit) << "</td><td>"
          << badge(p.origin.kind) << "</td><td><small>" << esc(p.origin.source) << "</small></td></tr>\n";
    }
    h << "</table>\n";
    for (const VariantResult* vp : variantsDefaultFirst(r)) {
        const VariantResult& v = *vp;
        const std::string vn = safeName(v.variant);
        h << "<h2 id=\"" << esc(vn) << "\">" << esc(vn) << defaultMark(cs, v.variant) << "</h2><p>" << esc(v.description)
          << "</p>\n";
        if (v.equilibrium) h << "<p>Start: " << esc(v.equilibrium->describe()) << ".</p>\n";
        const Verdict d = calcVerdict(r, v);
        h << "<p class=\"" << esc(d.status) << "\"><b>" << esc(describeVerdictStatus(d.status)) << ":</b> "
          << esc(d.why) << "</p>\n";
        if (!v.variant.empty()) {
            const VariantSpec& vs = cs.variant(v.variant);
            if (vs.param_set) {
                // Which parameter set made this result, and on what data it was fitted.
                const AppliedParamSet& ps = *vs.param_set;
                std::string vals;
                for (const auto& x : ps.values) vals += (vals.empty() ? "" : ", ") + x;
                h << "<p>Parameter set <code>" << esc(ps.file) << "</code> (" << esc(vals) << "), fitted on "
                  << esc(ps.fitted_on) << "; " << esc(ps.code_version) << ", " << esc(ps.created) << ".</p>\n";
            }
        }
        if (!v.ok) continue;
        if (!v.variant.empty()) {
            const VariantSpec& vs = cs.variant(v.variant);
            if (!vs.laws.empty()) {
                std::string laws;
                for (const auto& l : vs.laws)
                    laws += (laws.empty() ? "" : ", ") + l.type + " " +
                            (l.isBodyPair() ? l.joint + " (" + l.body + " relative to " + l.relative_to + ")" : "on " + l.joint) +
                            (l.coordinate.empty() ? "" : " (" + l.coordinate + ")");
                h << "<p>Laws this variant adds to the model: " << esc(laws) << " (their parameters below).</p>\n";
            }
            ParamMap changed = vs.law_params;  // what the variant adds, then what it sets
            for (const auto& [name, p] : vs.set) changed[name] = p;
            if (!changed.empty()) {
                h << "<table><tr><th>parameter changed</th><th>value</th><th>origin</th><th>source</th></tr>\n";
                for (const auto& [name, p] : changed) {
                    std::string vals;
                    double scale = 1;
                    try {
                        scale = parseUnit(p.unit.empty() ? p.si_unit : p.unit).to_si;
                    } catch (const std::exception&) {
                    }
                    for (double x : p.value) vals += (vals.empty() ? "" : ", ") + num(x / scale, "{:.5g}");
                    h << "<tr><td>" << esc(name) << "</td><td>" << vals << " " << esc(p.unit) << "</td><td>"
                      << badge(p.origin.kind) << "</td><td><small>" << esc(p.origin.source) << "</small></td></tr>\n";
                }
                h << "</table>\n";
            }
        }
        if (!v.scores.empty()) {
            h << "<table><tr><th>channel</th><th>R</th><th>grade</th><th>Z</th><th>E<sub>P</sub></th>"
                 "<th>E<sub>M</sub></th><th>E<sub>S</sub></th><th>shift [ms]</th><th>S&amp;G M</th><th>S&amp;G P</th>"
                 "<th>NRMS</th><th>inside corridor</th></tr>\n";
            for (const auto& sc : v.scores) {
                h << "<tr><td>" << esc(sc.channel) << "</td><td>" << num(sc.iso.total, "{:.3f}") << "</td><td class=\""
                  << esc(sc.iso.grade) << "\">" << esc(sc.iso.grade) << "</td><td>" << num(sc.iso.corridor, "{:.3f}")
                  << "</td><td>" << num(sc.iso.phase, "{:.3f}") << "</td><td>" << num(sc.iso.magnitude, "{:.3f}")
                  << "</td><td>" << num(sc.iso.slope, "{:.3f}") << "</td><td>" << num(sc.iso.shift_s * 1e3, "{:+.1f}")
                  << "</td><td>" << num(sc.sprague_geers.M, "{:+.3f}") << "</td><td>"
                  << num(sc.sprague_geers.P, "{:.3f}") << "</td><td>" << num(sc.normalised_rms, "{:.3f}") << "</td><td>";
                for (const auto& cr : sc.corridors)
                    h << num(100 * cr.fraction_inside, "{:.0f}") << " % <small>(" << esc(cr.method) << ")</small><br>";
                h << "</td></tr>\n";
            }
            h << "</table>\n";
            if (!r.ceiling.empty()) writeCeilingTable(h, r, v);
            if (!v.peer_scores.empty()) writePeerTable(h, v);
        }
        if (!r.has_reference) {
            int gating = 0;
            for (const auto& q : v.requirements) gating += q.role == "gating";
            h << "<p class=\"unscored\">No reference time series, not scored: " << esc(cs.reference.label)
              << ". The channels below are the model's prediction (series.csv)"
              << (!v.requirements.empty() && gating == 0 ? "; the checks below are not pass/fail (none is gating)" : "")
              << ".</p>\n";
        }
        if (!v.requirements.empty()) {
            h << "<table><tr><th>role</th><th>requirement</th><th>value</th><th>limit</th><th>verdict</th>"
                 "<th>source</th></tr>\n";
            for (const auto& q : v.requirements) {
                const bool gate = q.role == "gating";
                const std::string verdict = gate                      ? (q.pass ? "pass" : "FAIL")
                                            : q.role == "calibration" ? (q.pass ? "met (by construction)" : "NOT met")
                                                                      : (q.pass ? "holds" : "does not hold");
                h << "<tr><td class=\"" << esc(q.role) << "\">" << esc(q.role)
                  << (q.role_reason.empty() ? "" : "<br><small>" + esc(q.role_reason) + "</small>") << "</td><td>"
                  << esc(q.text) << "</td><td>" << num(q.value) << " " << esc(q.value_unit) << "<br><small>"
                  << esc(q.detail) << "</small></td><td>" << (std::isfinite(q.lo) ? num(q.lo) + " .. " : "&le; ")
                  << num(q.hi) << " " << esc(q.value_unit) << "</td><td class=\""
                  << (gate ? (q.pass ? "pass" : "fail") : esc(q.role)) << "\">" << verdict << "</td><td>"
                  << badge(q.origin.kind) << " <small>" << esc(q.origin.source) << "</small></td></tr>\n";
            }
            h << "</table>\n";
        }
        // Signed extremes of every channel: the numbers behind the plots.
        h << "<details><summary>peaks of every channel (signed maximum and minimum, with times)</summary>"
             "<table><tr><th>channel</th><th>max</th><th>at [ms]</th><th>min</th><th>at [ms]</th></tr>\n";
        for (const auto& c : v.series.channels) {
            if (c.values.empty()) continue;
            size_t imax = 0, imin = 0;
            for (size_t k = 1; k < c.values.size(); ++k) {
                if (c.values[k] > c.values[imax]) imax = k;
                if (c.values[k] < c.values[imin]) imin = k;
            }
            h << "<tr><td>" << esc(c.name) << "</td><td>" << num(toDisplay(c.values[imax], c.unit), "{:.4g}") << " "
              << esc(c.unit) << "</td><td>" << num(v.series.t[imax] * 1e3, "{:.1f}") << "</td><td>"
              << num(toDisplay(c.values[imin], c.unit), "{:.4g}") << " " << esc(c.unit) << "</td><td>"
              << num(v.series.t[imin] * 1e3, "{:.1f}") << "</td></tr>\n";
        }
        h << "</table></details>\n<div class=\"plots\">";
        std::vector<std::string> pictures;
        for (const auto& ch : cs.channels) pictures.push_back(channelPlotBase(v.variant, ch.name));
        for (const auto& xp : cs.xy_plots) pictures.push_back(safeName(v.variant) + "/xy_" + xp.name);
        for (const auto& p : pictures)
            h << "<a href=\"" << esc(p) << ".html\"><img src=\"" << esc(p) << ".png\" width=\"" << kPlotWidth
              << "\" height=\"" << kPlotHeight << "\" alt=\"" << esc(p) << "\"></a>";
        h << "</div><p><small>series: <a href=\"" << esc(vn) << "/series.csv\">" << esc(vn)
          << "/series.csv</a></small></p>\n";
        // One page per picture: the plot at full size and its numbers.
        for (const auto& ch : cs.channels) {
            std::ostringstream pg;
            pg << pageHead(cs.id + " " + vn + " " + ch.name) << "<p><a href=\"../index.html#" << esc(vn) << "\">&larr; "
               << esc(cs.id) << " &middot; " << esc(vn) << "</a></p>\n<h1>" << esc(ch.name) << " <small>["
               << esc(ch.unit) << "]</small></h1>\n<p>" << esc(ch.convention) << "</p>\n<img src=\"" << esc(ch.name)
               << ".png\" width=\"" << kPlotWidth << "\" height=\"" << kPlotHeight << "\" alt=\"" << esc(ch.name)
               << "\">\n<table>";
            for (const auto& sc : v.scores)
                if (sc.channel == ch.name)
                    pg << fmt::format(
                        "<tr><th>ISO/TS 18571 R</th><td>{:.3f} ({})</td></tr><tr><th>corridor Z</th><td>{:.3f}</td></tr>"
                        "<tr><th>phase E<sub>P</sub></th><td>{:.3f} (shift {:+.1f} ms)</td></tr>"
                        "<tr><th>magnitude E<sub>M</sub></th><td>{:.3f}</td></tr><tr><th>slope E<sub>S</sub></th>"
                        "<td>{:.3f}</td></tr><tr><th>Sprague &amp; Geers M, P</th><td>{:+.3f}, {:.3f}</td></tr>",
                        sc.iso.total, esc(sc.iso.grade), sc.iso.corridor, sc.iso.phase, sc.iso.shift_s * 1e3,
                        sc.iso.magnitude, sc.iso.slope, sc.sprague_geers.M, sc.sprague_geers.P);
            pg << "<tr><th>scored against</th><td>"
               << (ch.compare && r.has_reference ? esc(cs.reference.label) + fmt::format(", {:g}-{:g} ms, filter ", cs.scoring.t_start * 1e3, std::min(cs.scoring.t_end, cs.sim.t_end) * 1e3) +
                                                       esc(filter)
                                                 : std::string("not scored"))
               << "</td></tr></table>\n<p><small>files: <a href=\"" << esc(ch.name) << ".dat\">" << esc(ch.name)
               << ".dat</a> (the plotted data), <a href=\"" << esc(ch.name) << ".gp\">" << esc(ch.name)
               << ".gp</a> (<code>gnuplot " << esc(ch.name) << ".gp</code> in this folder redraws it), "
               << "<a href=\"series.csv\">series.csv</a></small></p>\n"
               << footer();
            writeFileAtomic((caseDir / vn / (ch.name + ".html")).string(), pg.str());
        }
        for (const auto& xp : cs.xy_plots) {
            std::ostringstream pg;
            pg << pageHead(cs.id + " " + vn + " " + xp.name) << "<p><a href=\"../index.html#" << esc(vn) << "\">&larr; "
               << esc(cs.id) << " &middot; " << esc(vn) << "</a></p>\n<h1>" << esc(xp.title.empty() ? xp.name : xp.title)
               << "</h1>\n<p>" << esc(xp.y) << " against " << esc(xp.x) << ".</p>\n<img src=\"xy_" << esc(xp.name)
               << ".png\" width=\"" << kPlotWidth << "\" height=\"" << kPlotHeight << "\" alt=\"" << esc(xp.name)
               << "\">\n<p><small>files: <a href=\"xy_" << esc(xp.name) << ".dat\">xy_" << esc(xp.name)
               << ".dat</a>, <a href=\"xy_" << esc(xp.name) << ".gp\">xy_" << esc(xp.name) << ".gp</a></small></p>\n"
               << footer();
            writeFileAtomic((caseDir / vn / ("xy_" + xp.name + ".html")).string(), pg.str());
        }
    }
    if (r.variants.size() > 1) {
        h << "<h2 id=\"all-variants\">All variants</h2><div class=\"plots\">";
        for (const auto& ch : cs.channels)
            h << "<a href=\"all-variants/" << esc(ch.name) << ".png\"><img src=\"all-variants/" << esc(ch.name)
              << ".png\" width=\"" << kPlotWidth << "\" height=\"" << kPlotHeight << "\" alt=\"" << esc(ch.name)
              << "\"></a>";
        h << "</div>\n";
    }
    h << footer();
    writeFileAtomic((caseDir / "index.html").string(), h.str());
}

}  // namespace neckval
