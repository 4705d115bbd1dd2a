#include "pipeline/baseline.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include <fmt/format.h>

#include "io/atomic_file.h"
#include "io/units.h"
#include "score/iso18571.h"
#include "signal/resample.h"

namespace neckval {
using nlohmann::json;

namespace {

constexpr double kErrorFactor = 5;      // tolerance = this x the measured integration difference
constexpr double kChannelFloor = 1e-6;  // of the channel's peak, when the accuracy moves nothing
constexpr double kScoreFloor = 1e-4;
constexpr double kDeclaredAccuracy = 2e-4;  // of the peak: test_declared_accuracy's bound
constexpr int kTubeSamples = 2;             // a jump's time may move this many output samples (as an extreme's)
const char* kSeriesFile = "expected_series.csv";

double getNum(const json& j) { return j.is_number() ? j.get<double>() : NAN; }

// |a - b|, 0 when both are NaN (a requirement never reached in either run).
double diffOf(double a, double b) {
    if (std::isnan(a) && std::isnan(b)) return 0;
    return std::abs(a - b);
}

// Rounded up to two significant digits, so the file reads plainly.
double roundUp2(double x) {
    if (!(x > 0)) return x;
    const double p = std::pow(10.0, std::floor(std::log10(x)) - 1);
    return std::ceil(x / p * (1 - 1e-12)) * p;
}

std::string seriesKey(const std::string& variant, const std::string& channel) {
    return variant.empty() ? channel : variant + "." + channel;
}

int strideOf(double output_dt) { return std::max(1, static_cast<int>(std::lround(kBaselineSeriesStep / output_dt))); }

const VariantResult* variantOf(const CaseResult& r, const std::string& name) {
    for (const auto& v : r.variants)
        if (v.variant == name) return &v;
    return nullptr;
}

// How far y_q (at t_q) lies outside the range of the curve (t, y) over
// [t_q - shift, t_q + shift] (0 inside; signed: the curve minus y_q). With
// shift 0 it is the plain difference at t_q.
double tubeDeviation(double t_q, double y_q, const std::vector<double>& t, const std::vector<double>& y,
                     double shift) {
    const double lo_t = t_q - shift - 1e-9, hi_t = t_q + shift + 1e-9;
    const auto first = std::lower_bound(t.begin(), t.end(), lo_t);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (auto it = first; it != t.end() && *it <= hi_t; ++it) {
        const double v = y[static_cast<size_t>(it - t.begin())];
        lo = std::min(lo, v), hi = std::max(hi, v);
    }
    // The curve's value at t_q itself (between samples when the grids differ).
    const double at = interpLinear(t, y, {std::clamp(t_q, t.front(), t.back())}).front();
    lo = std::min(lo, at), hi = std::max(hi, at);
    return y_q > hi ? hi - y_q : y_q < lo ? lo - y_q
                                          : 0.0;
}

// A channel's largest difference in one variant between the run and the
// tight run (display units) and where: plain, and allowing kTubeSamples
// output samples of shift.
struct ChannelError {
    double err = 0, time = 0;
    double tube_err = 0, tube_time = 0;
};

// Per channel: its unit, its peak over every variant, and the errors per variant.
struct ChannelErrors {
    std::string unit;
    double peak = 0;
    std::map<std::string, ChannelError> variants;
};

std::map<std::string, ChannelErrors> channelErrors(const CaseResult& run, const CaseResult& tight) {
    std::map<std::string, ChannelErrors> out;
    const double shift = kTubeSamples * run.spec.sim.output_dt;
    for (const auto& v : run.variants) {
        if (!v.ok) continue;
        const VariantResult* tv = variantOf(tight, v.variant);
        for (const auto& c : v.series.channels) {
            ChannelErrors& ce = out[c.name];
            ChannelError& e = ce.variants[v.variant];
            ce.unit = c.unit;
            const double toDisp = 1.0 / parseUnit(c.unit).to_si;
            const SeriesChannel* tc = tv && tv->ok ? tv->series.find(c.name) : nullptr;
            for (size_t k = 0; k < c.values.size(); ++k) {
                ce.peak = std::max(ce.peak, std::abs(c.values[k]) * toDisp);
                if (!tc || tc->values.size() != c.values.size()) continue;
                const double d = std::abs(c.values[k] - tc->values[k]) * toDisp;
                if (d > e.err) e.err = d, e.time = v.series.t[k];
                if (d <= e.tube_err) continue;  // the tube deviation is never larger
                const double dt = std::abs(tubeDeviation(v.series.t[k], c.values[k], tv->series.t, tc->values, shift)) * toDisp;
                if (dt > e.tube_err) e.tube_err = dt, e.tube_time = v.series.t[k];
            }
        }
    }
    return out;
}

// Decimals to write a channel with: rounding <= tol / 20.
int decimalsFor(double tol) { return std::clamp(static_cast<int>(std::ceil(-std::log10(tol / 20))), 0, 15); }

std::string formatSeries(const CaseResult& run, const json& channelTols, const std::string& header) {
    const int stride = strideOf(run.spec.sim.output_dt);
    struct Col {
        std::string key, unit;
        const std::vector<double>* v;
        double toDisp;
        int dec;
    };
    std::vector<Col> cols;
    const std::vector<double>* t = nullptr;
    for (const auto& v : run.variants) {
        if (!v.ok) continue;
        if (!t) t = &v.series.t;
        for (const auto& c : v.series.channels) {
            const double tol = channelTols.contains(c.name) ? getNum(channelTols[c.name].at("abs")) : 1e-9;
            cols.push_back({seriesKey(v.variant, c.name), c.unit, &c.values, 1.0 / parseUnit(c.unit).to_si,
                            decimalsFor(tol)});
        }
    }
    std::string s = header;
    s += "time [ms]";
    for (const auto& c : cols) s += fmt::format(",{} [{}]", c.key, c.unit);
    s += "\n";
    if (!t) return s;
    for (size_t k = 0; k < t->size(); k += stride) {
        s += fmt::format("{:.4f}", (*t)[k] * 1e3);
        for (const auto& c : cols) {
            std::string cell = fmt::format("{:.{}f}", (*c.v)[k] * c.toDisp, c.dec);
            if (cell.find_first_not_of("-0.") == std::string::npos) cell = "0";  // no "-0.000"
            s += "," + cell;
        }
        s += "\n";
    }
    return s;
}

std::string seriesHeader(const CaseResult& run) {
    const int stride = strideOf(run.spec.sim.output_dt);
    return fmt::format(
        "# Regression baseline of case {}: every channel of every variant (column variant.channel), "
        "model_result of `neckval baseline {} --write`, a self-check, not validation.\n"
        "# Every {}th output sample (output_dt {:g} ms, stored step {:g} ms); values in the column's unit, "
        "to tol/20 (tolerances in expected.json).\n",
        run.spec.id, run.spec.id, stride, run.spec.sim.output_dt * 1e3, stride * run.spec.sim.output_dt * 1e3);
}

// The injury outputs a variant's result.json holds (pipeline/injury_outputs),
// flattened: HIC15, HIC36, the peak head acceleration, Nij's maximum and each
// upper-neck peak, by key, with their units. Absent ones are left out.
struct InjuryValue {
    std::string key, unit;
    double value;
};
std::vector<InjuryValue> injuryValues(const json& variant) {
    std::vector<InjuryValue> out;
    if (!variant.contains("injury") || !variant.at("injury").is_object()) return out;
    const json& in = variant.at("injury");
    for (const char* h : {"hic15", "hic36"})
        if (in.contains(h) && in.at(h).is_object()) out.push_back({h, "1", getNum(in.at(h).at("value"))});
    if (in.contains("head_accel_peak") && in.at("head_accel_peak").is_object())
        out.push_back({"head_accel_peak", "g", getNum(in.at("head_accel_peak").at("value_g"))});
    if (in.contains("nij") && in.at("nij").is_object() && in.at("nij").contains("max"))
        out.push_back({"nij_max", "1", getNum(in.at("nij").at("max"))});
    if (in.contains("upper_neck") && in.at("upper_neck").is_object())
        for (auto p = in.at("upper_neck").begin(); p != in.at("upper_neck").end(); ++p)
            if (p.value().is_object() && p.value().contains("value"))
                out.push_back({"upper_neck_" + p.key(), p.value().value("unit", ""), getNum(p.value().at("value"))});
    return out;
}

// The dimensionless scores stored per compared channel, by name.
std::vector<std::pair<std::string, double>> scoreParts(const json& s) {
    const json& iso = s.at("iso18571");
    std::vector<std::pair<std::string, double>> p;
    for (const char* part : {"total", "corridor", "phase", "magnitude", "slope"}) p.emplace_back(part, getNum(iso.at(part)));
    if (s.contains("sprague_geers"))
        for (const char* part : {"M", "P", "C"}) p.emplace_back(std::string("sprague_geers_") + part, getNum(s["sprague_geers"].at(part)));
    if (s.contains("normalised_rms")) p.emplace_back("normalised_rms", getNum(s.at("normalised_rms")));
    return p;
}

const json* findByKey(const json& arr, const char* key, const std::string& value) {
    for (const auto& e : arr)
        if (e.at(key).get<std::string>() == value) return &e;
    return nullptr;
}

// The phase score moves in steps of one sample of shift (a correlation
// peak between two samples may flip to its neighbour): a score part's
// allowance for one such step, the total's the phase weight times it.
double phaseStepAllowance(const std::string& part, const json& score) {
    const Iso18571Settings iso;
    const double samples = score.contains("samples") ? getNum(score.at("samples")) : 0;
    const double step = samples > 0 ? iso.kP / (iso.max_shift_fraction * samples) : 0;
    return part == "phase" ? step : part == "total" ? iso.w_phase * step
                                                    : 0.0;
}

bool isFixed(const json& previous, const char* group, const std::string& name) {
    return !previous.is_null() && previous.contains("tolerances") && previous["tolerances"].contains(group) &&
           previous["tolerances"][group].contains(name) && previous["tolerances"][group][name].value("fixed", false);
}

json channelTolerances(const BaselineRun& run, const BaselineRun& tight, const json& previous) {
    const double acc = run.run.spec.sim.accuracy, dt_ms = run.run.spec.sim.output_dt * 1e3;
    json ch = json::object();
    std::map<std::string, ChannelErrors> errs = channelErrors(run.run, tight.run);
    // Channels with key values but no series (hand-made runs): their peak.
    for (const auto& v : run.result.at("variants"))
        for (auto it = v.at("key_values").begin(); it != v.at("key_values").end(); ++it) {
            ChannelErrors& e = errs[it.key()];
            e.unit = it.value().at("unit");
            for (const char* part : {"max", "min"}) {
                const double m = std::abs(getNum(it.value().at(part)));
                if (std::isfinite(m)) e.peak = std::max(e.peak, m);
            }
        }
    auto where = [](const std::string& v) { return v.empty() ? std::string("the run") : v; };
    for (const auto& [name, ce] : errs) {
        if (isFixed(previous, "channels", name)) {
            ch[name] = previous["tolerances"]["channels"][name];
            continue;
        }
        // Variants within what test_declared_accuracy holds the default
        // variant to are compared at the same times and set the channel's
        // tolerance; a variant beyond it (e.g. a law switching branch, a
        // jump whose time the accuracy places to a step or two) gets its
        // own, its curve allowed to move by kTubeSamples output samples.
        const double bound = kDeclaredAccuracy * ce.peak;
        const double floor = std::max(kChannelFloor * ce.peak, 1e-12);
        double err = 0;
        std::string worst;
        for (const auto& [v, e] : ce.variants)
            if (e.err <= bound && e.err >= err) err = e.err, worst = v;
        const double tol = roundUp2(std::max(kErrorFactor * err, floor));
        json entry;
        entry["abs"] = tol;
        entry["unit"] = ce.unit;
        entry["measured_difference"] = err;
        if (kErrorFactor * err >= floor)
            entry["reason"] = fmt::format(
                "{:g} x the largest difference between accuracy {:g} (case.toml) and {:g}: {:.3g} {} at {:.1f} ms in "
                "{} ({:.4f} % of the channel's peak {:.4g} {})",
                kErrorFactor, acc, kBaselineTightAccuracy, err, ce.unit, ce.variants.at(worst).time * 1e3,
                where(worst), 100 * err / ce.peak, ce.peak, ce.unit);
        else
            entry["reason"] = fmt::format(
                "the accuracy moves this channel by {:.3g} {} only (accuracy {:g} against {:g}): {:g} of its peak "
                "{:.4g} {}, for round-off",
                err, ce.unit, acc, kBaselineTightAccuracy, kChannelFloor, ce.peak, ce.unit);
        for (const auto& [v, e] : ce.variants) {
            if (e.err <= bound) continue;
            entry["variants"][v] = {
                {"abs", roundUp2(std::max(kErrorFactor * e.tube_err, tol))},
                {"unit", ce.unit},
                {"time_shift_ms", kTubeSamples * dt_ms},
                {"measured_difference", e.tube_err},
                {"reason",
                 fmt::format("at the same time accuracy {:g} and {:g} differ by {:.3g} {} at {:.1f} ms ({:.3f} % of "
                             "the channel's peak), beyond the {:g} % the declared accuracy holds the default variant "
                             "to: this variant's curve may move by {} output samples ({:g} ms, as an extreme's time "
                             "may), within which they differ by {:.3g} {} at {:.1f} ms; {:g} x that",
                             acc, kBaselineTightAccuracy, e.err, ce.unit, e.time * 1e3, 100 * e.err / ce.peak,
                             100 * kDeclaredAccuracy, kTubeSamples, kTubeSamples * dt_ms, e.tube_err, ce.unit,
                             e.tube_time * 1e3, kErrorFactor)}};
        }
        ch[name] = entry;
    }
    return ch;
}

// A channel's tolerance in a variant: its own entry, if it has one.
const json& toleranceFor(const json& channels, const std::string& channel, const std::string& variant) {
    const json& c = channels.at(channel);
    if (c.contains("variants") && c["variants"].contains(variant)) return c["variants"][variant];
    return c;
}

}  // namespace

Baseline makeBaseline(const BaselineRun& run, const BaselineRun& tight, const json& previous) {
    const CaseSpec& cs = run.run.spec;
    const std::string id = run.result.at("case");
    Baseline out;
    json& b = out.expected;
    b["case"] = id;
    b["about"] =
        "Regression baseline (a self-check against this project's own earlier output, not validation): made by "
        "`neckval baseline " +
        id + " --write` from a run judged correct; tolerances state their reasons.";
    const int stride = strideOf(cs.sim.output_dt);
    b["series"] = {
        {"file", kSeriesFile},
        {"every_nth_output_sample", stride},
        {"step_ms", stride * cs.sim.output_dt * 1e3},
        {"reason",
         fmt::format("every channel's whole curve, every {}th output sample ({:g} ms): the fastest feature of any case "
                     "input (a 2 ms pulse edge) spans two stored samples, so a change of shape lasting 1 ms or more "
                     "moves a stored sample; the extrema below are checked at every output sample ({:g} ms); the "
                     "file stays small enough to diff",
                     stride, stride * cs.sim.output_dt * 1e3, cs.sim.output_dt * 1e3)}};

    json tol;
    tol["derived_from"] = fmt::format(
        "a second run of every variant at accuracy {:g} against this one at the case's declared accuracy {:g}; "
        "each tolerance is {:g}x the largest difference measured (the step sequence, and with it the result, "
        "changes by about the integration error across compilers and libm versions)",
        kBaselineTightAccuracy, cs.sim.accuracy, kErrorFactor);
    tol["channels"] = channelTolerances(run, tight, previous);

    // Scores: the largest change of any stored score between the two runs.
    double scoreErr = 0;
    std::string scoreWhere = "none";
    std::map<std::string, const json*> tightVars;
    for (const auto& v : tight.result.at("variants")) tightVars[v.at("name").get<std::string>()] = &v;
    for (const auto& v : run.result.at("variants")) {
        const std::string name = v.at("name");
        if (!tightVars.count(name)) continue;
        for (const auto& s : v.at("scores")) {
            const json* ts = findByKey(tightVars[name]->at("scores"), "channel", s.at("channel"));
            if (!ts) continue;
            const auto a = scoreParts(s), c = scoreParts(*ts);
            for (size_t i = 0; i < a.size() && i < c.size(); ++i) {
                const double d = std::max(0.0, diffOf(a[i].second, c[i].second) - phaseStepAllowance(a[i].first, s));
                if (d > scoreErr) {
                    scoreErr = d;
                    scoreWhere = name + " " + s.at("channel").get<std::string>() + " " + a[i].first;
                }
            }
        }
    }
    const double scoreTol = roundUp2(std::max(kErrorFactor * scoreErr, kScoreFloor));
    tol["score_abs"] = {
        {"value", scoreTol},
        {"measured_difference", scoreErr},
        {"reason", fmt::format("every score (ISO/TS 18571, Sprague & Geers, normalised RMS): the larger of {:g} x the "
                               "largest change between accuracy {:g} and {:g} ({:.3g}, {}) and {:g}; the ISO phase "
                               "score (and the total by its weight) may in addition move by one sample of shift, "
                               "beyond which the change is measured",
                               kErrorFactor, cs.sim.accuracy, kBaselineTightAccuracy, scoreErr, scoreWhere, kScoreFloor)}};
    tol["time_abs_ms"] = {
        {"value", 2 * cs.sim.output_dt * 1e3},
        {"reason", fmt::format("two output samples ({:g} ms each, case.toml output_dt): an extreme may move to the "
                               "neighbouring sample; it grows by the extreme's spread (a plateau)",
                               cs.sim.output_dt * 1e3)}};

    // Requirements: per id, the largest change between the runs; a value in
    // its channel's unit is never held tighter than the channel.
    json rt = json::object();
    for (const auto& v : run.result.at("variants")) {
        const std::string name = v.at("name");
        for (const auto& r : v.at("requirements")) {
            const std::string rid = r.at("id");
            if (isFixed(previous, "requirements", rid)) {
                rt[rid] = previous["tolerances"]["requirements"][rid];
                continue;
            }
            const json* tr = tightVars.count(name) ? findByKey(tightVars[name]->at("requirements"), "id", rid) : nullptr;
            const double d = tr ? diffOf(getNum(r.at("value")), getNum(tr->at("value"))) : 0;
            const double measured = std::max(d, rt.contains(rid) ? getNum(rt[rid].at("measured_difference")) : 0.0);
            const std::string unit = r.at("unit"), chName = r.at("channel");
            const json& chTol = tol["channels"];
            const bool inChannelUnit = chTol.contains(chName) && chTol[chName].at("unit") == unit;
            const double mag = std::isfinite(getNum(r.at("value"))) ? std::abs(getNum(r.at("value"))) : 0;
            const double floor = inChannelUnit ? getNum(toleranceFor(chTol, chName, name).at("abs")) : std::max(kChannelFloor * mag, 1e-9);
            const double value = roundUp2(std::max({kErrorFactor * measured, floor,
                                                    rt.contains(rid) ? getNum(rt[rid].at("abs")) : 0.0}));
            rt[rid] = {{"abs", value},
                       {"unit", unit},
                       {"measured_difference", measured},
                       {"reason", fmt::format("the larger of {:g} x the largest change of the value between accuracy "
                                              "{:g} and {:g} ({:.3g} {}) and {}",
                                              kErrorFactor, cs.sim.accuracy, kBaselineTightAccuracy, measured, unit,
                                              inChannelUnit ? "the tolerance of its channel " + chName
                                                            : fmt::format("{:g} of the value", kChannelFloor))}};
        }
    }
    tol["requirements"] = rt;

    // Injury outputs: per key, the largest change between the runs (HIC
    // grows as the acceleration to the 2.5th power, so it moves more than
    // its channel, and is held to its own measured change).
    json it = json::object();
    for (const auto& v : run.result.at("variants")) {
        const std::string name = v.at("name");
        const auto tightVals = tightVars.count(name) ? injuryValues(*tightVars[name]) : std::vector<InjuryValue>{};
        for (const auto& iv : injuryValues(v)) {
            double d = 0;
            for (const auto& tv : tightVals)
                if (tv.key == iv.key) d = diffOf(iv.value, tv.value);
            const double measured = std::max(d, it.contains(iv.key) ? getNum(it[iv.key].at("measured_difference")) : 0.0);
            const double mag = std::isfinite(iv.value) ? std::abs(iv.value) : 0;
            const double value = roundUp2(std::max({kErrorFactor * measured, std::max(kChannelFloor * mag, 1e-9),
                                                    it.contains(iv.key) ? getNum(it[iv.key].at("abs")) : 0.0}));
            it[iv.key] = {{"abs", value},
                          {"unit", iv.unit},
                          {"measured_difference", measured},
                          {"reason", fmt::format("the larger of {:g} x the largest change between accuracy {:g} and "
                                                 "{:g} over the variants ({:.3g} {}) and {:g} of the value",
                                                 kErrorFactor, cs.sim.accuracy, kBaselineTightAccuracy, measured,
                                                 iv.unit, kChannelFloor)}};
        }
    }
    if (!it.empty()) tol["injury"] = it;
    b["tolerances"] = tol;

    json vars = json::object();
    for (const auto& v : run.result.at("variants")) {
        json jv;
        jv["ok"] = v.at("ok");
        json sc = json::object();
        for (const auto& s : v.at("scores")) {
            json parts = json::object();
            for (const auto& [part, value] : scoreParts(s)) parts[part] = std::isfinite(value) ? json(value) : json(nullptr);
            parts["grade"] = s.at("iso18571").at("grade");
            sc[s.at("channel").get<std::string>()] = parts;
        }
        jv["scores"] = sc;
        jv["key_values"] = v.at("key_values");
        json rq = json::object();
        for (const auto& r : v.at("requirements"))
            rq[r.at("id").get<std::string>()] = {{"pass", r.at("pass")}, {"value", r.at("value")}, {"unit", r.at("unit")}, {"channel", r.at("channel")}};
        jv["requirements"] = rq;
        const auto inj = injuryValues(v);
        if (!inj.empty()) {
            json ji = json::object();
            for (const auto& iv : inj) ji[iv.key] = std::isfinite(iv.value) ? json(iv.value) : json(nullptr);
            jv["injury"] = ji;
        }
        vars[v.at("name").get<std::string>()] = jv;
    }
    b["variants"] = vars;
    out.series_csv = formatSeries(run.run, tol["channels"], seriesHeader(run.run));
    return out;
}

std::string baselineSeriesCsv(const CaseResult& run, const json& expected) {
    return formatSeries(run, expected.at("tolerances").at("channels"),
                        "# This run's series in the format of " + std::string(kSeriesFile) + " (diff the two).\n");
}

namespace {

// Whole curves: each stored column against this run on the stored grid.
void checkCurves(const CaseResult& run, const json& tolChannels, const CsvTable& stored, BaselineCheck& c,
                 const std::function<void(bool, const std::string&)>& check) {
    std::map<std::string, bool> seen;
    const std::vector<double>& ts = stored.time();
    for (const auto& v : run.variants) {
        if (!v.ok) continue;
        for (const auto& ch : v.series.channels) {
            const std::string key = seriesKey(v.variant, ch.name);
            seen[key] = true;
            if (!stored.has(key)) {
                check(false, key + ": no stored series in " + stored.path + " (rewrite the baseline with --write)");
                continue;
            }
            if (!tolChannels.contains(ch.name)) {
                check(false, key + ": no tolerance for channel " + ch.name + " in expected.json");
                continue;
            }
            if (ts.back() > v.series.t.back() + 1e-9 || ts.front() < v.series.t.front() - 1e-9) {
                check(false, fmt::format("{}: stored series spans {:g} .. {:g} ms, this run {:g} .. {:g} ms", key,
                                         ts.front() * 1e3, ts.back() * 1e3, v.series.t.front() * 1e3,
                                         v.series.t.back() * 1e3));
                continue;
            }
            const json& tj = toleranceFor(tolChannels, ch.name, v.variant);
            CurveDeviation d;
            d.variant = v.variant;
            d.channel = ch.name;
            d.unit = tj.at("unit");
            const double toDisp = 1.0 / parseUnit(d.unit).to_si;
            d.tol = getNum(tj.at("abs"));
            d.t_s = ts;
            const double shift = tj.contains("time_shift_ms") ? getNum(tj["time_shift_ms"]) * 1e-3 : 0.0;
            const CsvColumn& sc = stored.column(key);
            const std::vector<double> now = interpLinear(v.series.t, ch.values, ts);
            double big = -1;
            for (size_t k = 0; k < ts.size(); ++k) {
                d.stored.push_back(sc.values[k] * toDisp);
                d.now.push_back(now[k] * toDisp);
                const double dev = tubeDeviation(ts[k], sc.values[k], v.series.t, ch.values, shift) * toDisp;
                if (std::abs(dev) > big) big = std::abs(dev), d.deviation = dev, d.time_ms = ts[k] * 1e3;
            }
            d.pass = std::abs(d.deviation) <= d.tol;
            check(d.pass, fmt::format("{} whole curve ({} samples{}): largest deviation {:+.3g} {} at {:.1f} ms "
                                      "(tol {:.3g} {})",
                                      key, ts.size(), shift > 0 ? fmt::format(", +/- {:g} ms", shift * 1e3) : "",
                                      d.deviation, d.unit, d.time_ms, d.tol, d.unit));
            c.curves.push_back(std::move(d));
        }
    }
    for (size_t i = 1; i < stored.columns.size(); ++i)
        if (!seen.count(stored.columns[i].name))
            check(false, stored.columns[i].name + ": stored series has no channel in this run");
}

}  // namespace

BaselineCheck checkBaseline(const BaselineRun& run, const json& expected, const CsvTable& series) {
    BaselineCheck c;
    const json& result = run.result;
    const json& tol = expected.at("tolerances");
    const double scoreTol = tol.at("score_abs").at("value");
    const double timeTol = tol.at("time_abs_ms").at("value");
    const json reqTol = tol.contains("requirements") ? tol["requirements"] : json::object();
    auto check = [&](bool ok, const std::string& what) {
        ++c.compared;
        if (!ok) {
            ++c.failed;
            c.pass = false;
        }
        c.lines.push_back(std::string(ok ? "ok    " : "FAIL  ") + what);
    };
    auto near = [](double a, double b, double t) { return diffOf(a, b) <= t; };
    std::map<std::string, const json*> got;
    for (const auto& v : result.at("variants")) got[v.at("name").get<std::string>()] = &v;
    for (auto it = expected.at("variants").begin(); it != expected.at("variants").end(); ++it) {
        const std::string name = it.key();
        const json& e = it.value();
        if (!got.count(name)) {
            check(false, "variant '" + name + "' is in the baseline but was not run");
            continue;
        }
        const json& g = *got[name];
        check(g.at("ok") == e.at("ok"), name + ": simulation " + (g.at("ok").get<bool>() ? "ran" : "FAILED") +
                                            " (baseline: " + (e.at("ok").get<bool>() ? "ran" : "failed") + ")");
        if (!g.at("ok").get<bool>()) continue;
        for (auto s = e.at("scores").begin(); s != e.at("scores").end(); ++s) {
            const json* gs = findByKey(g.at("scores"), "channel", s.key());
            if (!gs) {
                check(false, name + " " + s.key() + ": no score in this run");
                continue;
            }
            for (const auto& [part, a] : scoreParts(*gs)) {
                if (!s.value().contains(part)) continue;  // not stored (an older baseline)
                const double b = getNum(s.value().at(part));
                const double t = scoreTol + phaseStepAllowance(part, *gs);
                check(near(a, b, t), fmt::format("{} {} score {} {:.4f} (baseline {:.4f}, tol {:.4f})", name, s.key(),
                                                 part, a, b, t));
            }
        }
        const json& gk = g.at("key_values");
        for (auto k = e.at("key_values").begin(); k != e.at("key_values").end(); ++k) {
            if (!gk.contains(k.key())) {
                check(false, name + " " + k.key() + ": channel missing in this run");
                continue;
            }
            const double vt = toleranceFor(tol.at("channels"), k.key(), name).at("abs");
            const std::string unit = k.value().at("unit");
            for (const char* part : {"max", "min"}) {
                const double a = getNum(gk[k.key()].at(part)), b = getNum(k.value().at(part));
                check(near(a, b, vt), fmt::format("{} {} {} {:.6g} {} (baseline {:.6g}, tol {:.3g})", name, k.key(),
                                                  part, a, unit, b, vt));
                const std::string tp = std::string(part) + "_time_ms";
                const double ta = getNum(gk[k.key()].at(tp)), tb = getNum(k.value().at(tp));
                // An extreme's time is defined only to its spread (the span of
                // samples within 0.1 % of the largest magnitude of it: a plateau,
                // two near-equal peaks): the tolerance grows by it (this run's
                // or the baseline's, the larger).
                const std::string sp = std::string(part) + "_spread_ms";
                double spread = gk[k.key()].contains(sp) ? getNum(gk[k.key()].at(sp)) : 0;
                if (k.value().contains(sp)) spread = std::max(spread, getNum(k.value().at(sp)));
                if (!std::isfinite(spread)) spread = 0;
                if (std::abs(b) > 10 * vt)
                    check(near(ta, tb, timeTol + spread), fmt::format("{} {} {} time {:.2f} ms (baseline {:.2f}, tol "
                                                                      "{:.2f})",
                                                                      name, k.key(), part, ta, tb, timeTol + spread));
            }
        }
        for (auto r = e.at("requirements").begin(); r != e.at("requirements").end(); ++r) {
            const json* gr = findByKey(g.at("requirements"), "id", r.key());
            if (!gr) {
                check(false, name + " requirement " + r.key() + ": not checked in this run");
                continue;
            }
            const bool pa = gr->at("pass"), pb = r.value().at("pass");
            check(pa == pb, fmt::format("{} requirement {}: {} (baseline {})", name, r.key(), pa ? "pass" : "fail",
                                        pb ? "pass" : "fail"));
            if (!reqTol.contains(r.key())) {
                check(false, name + " requirement " + r.key() + ": no tolerance in expected.json");
                continue;
            }
            const double a = getNum(gr->at("value")), b = getNum(r.value().at("value"));
            const double t = getNum(reqTol[r.key()].at("abs"));
            const std::string unit = r.value().at("unit");
            check(near(a, b, t), fmt::format("{} requirement {} value {:.6g} {} (baseline {:.6g}, tol {:.3g})", name,
                                             r.key(), a, unit, b, t));
        }
        if (e.contains("injury")) {
            const json injTol = tol.contains("injury") ? tol["injury"] : json::object();
            const auto gotInj = injuryValues(g);
            for (auto i = e.at("injury").begin(); i != e.at("injury").end(); ++i) {
                const InjuryValue* gi = nullptr;
                for (const auto& x : gotInj)
                    if (x.key == i.key()) gi = &x;
                if (!gi) {
                    check(false, name + " injury " + i.key() + ": not computed in this run");
                    continue;
                }
                if (!injTol.contains(i.key())) {
                    check(false, name + " injury " + i.key() + ": no tolerance in expected.json");
                    continue;
                }
                const double b = getNum(i.value()), t = getNum(injTol[i.key()].at("abs"));
                check(near(gi->value, b, t), fmt::format("{} injury {} {:.6g} {} (baseline {:.6g}, tol {:.3g})", name,
                                                         i.key(), gi->value, gi->unit, b, t));
            }
        }
    }
    for (const auto& [name, v] : got)
        if (!expected.at("variants").contains(name)) check(false, "variant '" + name + "' has no baseline (run with --write)");
    checkCurves(run.run, tol.at("channels"), series, c, check);
    return c;
}

BaselineFiles readBaselineFiles(const std::string& case_dir) {
    namespace fs = std::filesystem;
    BaselineFiles f;
    const fs::path expPath = fs::path(case_dir) / "expected.json";
    if (!fs::exists(expPath))
        throw std::runtime_error(expPath.string() + ": no baseline; create it with `neckval baseline " + case_dir +
                                 " --write` after checking the run");
    std::ifstream in(expPath);
    try {
        f.expected = json::parse(in);
    } catch (const json::exception& e) {
        throw std::runtime_error(expPath.string() + ": not valid JSON: " + e.what());
    }
    if (!f.expected.contains("series") || !f.expected["series"].contains("file"))
        throw std::runtime_error(expPath.string() +
                                 ": no \"series\": {\"file\": ...} (a baseline older than whole-curve "
                                 "checks); rewrite it with `neckval baseline " +
                                 case_dir + " --write`");
    f.series = readCsv((fs::path(case_dir) / f.expected["series"]["file"].get<std::string>()).string());
    return f;
}

void writeBaselineFiles(const std::string& case_dir, const Baseline& b) {
    namespace fs = std::filesystem;
    writeFileAtomic((fs::path(case_dir) / kSeriesFile).string(), b.series_csv);
    writeFileAtomic((fs::path(case_dir) / "expected.json").string(), b.expected.dump(2) + "\n");
}

}  // namespace neckval
