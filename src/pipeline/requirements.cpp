#include "pipeline/requirements.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/units.h"
#include "score/injury.h"
#include "signal/cfc.h"
#include "signal/resample.h"

namespace neckval {
namespace {

const ChannelSpec& channelSpec(const CaseSpec& cs, const std::string& name) {
    for (const auto& c : cs.channels)
        if (c.name == name) return c;
    throw std::invalid_argument(cs.path + ": no channel '" + name + "'");
}

// First time y reaches `level` (linear interpolation between samples);
// NaN if it never does.
double firstCrossing(const std::vector<double>& t, const std::vector<double>& y, double level) {
    if (!y.empty() && y[0] >= level) return t[0];
    for (size_t k = 1; k < y.size(); ++k)
        if (y[k] >= level && y[k - 1] < level)
            return t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]);
    return std::nan("");
}

// The first time y comes back down through `level` after its maximum
// (a falling crossing); NaN if it never does.
double fallingCrossing(const std::vector<double>& t, const std::vector<double>& y, double level) {
    if (y.empty()) return std::nan("");
    const size_t imax = static_cast<size_t>(std::max_element(y.begin(), y.end()) - y.begin());
    for (size_t k = imax + 1; k < y.size(); ++k)
        if (y[k] <= level && y[k - 1] > level)
            return t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]);
    return std::nan("");
}

double crossingOf(const RequirementSpec& r, const std::vector<double>& t, const std::vector<double>& y) {
    return r.direction == "falling" ? fallingCrossing(t, y, r.level) : firstCrossing(t, y, r.level);
}

bool insideInterval(const CaseSpec& cs, double t) {
    return t >= cs.scoring.t_start - 1e-12 && t <= cs.scoring.t_end + 1e-12;
}

double toDisplay(double si, const std::string& unit) { return si / parseUnit(unit).to_si; }

const char* crossingVerb(const RequirementSpec& r) { return r.direction == "falling" ? "falls back to" : "reaches"; }

// The lo..hi limits of a requirement on value +/- value_tol, in display units.
void setValueLimits(const RequirementSamples& x, RequirementResult& out) {
    out.value_unit = x.ch.unit;
    out.lo = (x.r.value - x.r.value_tol) * x.to_display;
    out.hi = (x.r.value + x.r.value_tol) * x.to_display;
}

void setTimeLimits(const RequirementSpec& r, RequirementResult& out) {
    out.value_unit = "ms";
    out.lo = (r.time - r.time_tol) * 1e3;
    out.hi = (r.time + r.time_tol) * 1e3;
}

size_t maxIndex(const std::vector<double>& v) {
    return static_cast<size_t>(std::max_element(v.begin(), v.end()) - v.begin());
}

using Box = std::optional<RequirementBox>;
using Samples = RequirementSamples;
using Result = RequirementResult;

void checkPeak(const Samples& x, Result& out) {
    const auto& r = x.r;
    const auto& v = x.v;
    size_t imax = 0;
    for (size_t k = 1; k < v.size(); ++k)
        if (v[k] > v[imax]) imax = k;
    out.value = v[imax] * x.to_display;
    out.value_unit = x.ch.unit;
    out.lo = r.kind == "peak_within" ? r.lo * x.to_display : -INFINITY;
    out.hi = r.hi * x.to_display;
    out.pass = v[imax] <= r.hi && (r.kind == "peak_at_most" || v[imax] >= r.lo);
    out.detail = fmt::format("peak {:.3g} {} at {:.1f} ms", out.value, x.ch.unit, x.t[imax] * 1e3);
}

// A channel's samples inside the scoring interval (s, SI).
void intervalSamples(const CaseSpec& cs, const Series& s, const std::string& channel, std::vector<double>& t,
                     std::vector<double>& v) {
    const auto& y = s.get(channel).values;
    for (size_t k = 0; k < s.t.size(); ++k)
        if (insideInterval(cs, s.t[k])) t.push_back(s.t[k]), v.push_back(y[k]);
}

// A deceleration pulse's times (49 CFR 572.7(c)(3)(ii)), s; NaN where the
// curve has no such crossing. mean: the mean over t2..t3 (SI).
struct PulseTimes {
    double t1 = NAN, t2 = NAN, t3 = NAN, t4 = NAN, mean = NAN;
    std::string problem;  // why the pulse could not be read (empty: read)
    int cfc = 0;
};

PulseTimes pulseTimes(const RequirementSpec& r, std::vector<double> t, std::vector<double> y, const std::string& unit) {
    PulseTimes p;
    p.cfc = static_cast<int>(r.cfc);
    if (p.cfc > 0 && t.size() > 2) {
        // Read at its channel class (572.11(e)(2): pendulum acceleration
        // Class 60). The record is first extended by its end values (at rest
        // before and after the pulse, as the pendulum is before impact), one
        // CFC period at each end: the phaseless filter spreads the onset
        // before the first sample, and t1 may then lie before t = 0.
        const double dt = t[1] - t[0];
        for (size_t k = 2; k < t.size(); ++k)
            if (std::abs((t[k] - t[k - 1]) - dt) > 1e-6 * dt) {
                p.problem = "the output grid is not uniform: CFC " + std::to_string(p.cfc) + " cannot be applied";
                return p;
            }
        const size_t n = t.size(), m = static_cast<size_t>(std::ceil(1.0 / (p.cfc * dt)));
        std::vector<double> te(n + 2 * m), ye(n + 2 * m);
        for (size_t k = 0; k < te.size(); ++k) {
            te[k] = t[0] + (static_cast<double>(k) - static_cast<double>(m)) * dt;
            ye[k] = k < m ? y.front() : k >= m + n ? y.back()
                                                   : y[k - m];
        }
        try {
            y = filterCfc(ye, dt, p.cfc, CfcVariant::SaeJ211);
        } catch (const std::invalid_argument& e) {
            p.problem = e.what();
            return p;
        }
        t = std::move(te);
    }
    const double lo = r.low_level, hi = r.high_level;
    auto at = [&](size_t k, double level) {  // the crossing of `level` on segment k-1..k
        return t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]);
    };
    p.t1 = lo > 0 ? firstCrossing(t, y, lo) : NAN;
    p.t2 = firstCrossing(t, y, hi);
    size_t k3 = 0;  // the segment of the last falling crossing of hi
    for (size_t k = y.size(); k-- > 1;)
        if (y[k - 1] >= hi && y[k] < hi) {
            k3 = k;
            break;
        }
    if (!std::isfinite(p.t2) || k3 == 0) {
        p.problem = fmt::format("the pulse never {} high_level ({:.4g} {})",
                                std::isfinite(p.t2) ? "falls back below" : "reaches", hi / parseUnit(unit).to_si, unit);
        return p;
    }
    p.t3 = at(k3, hi);
    if (lo > 0)
        for (size_t k = k3; k < y.size(); ++k)
            if (y[k - 1] >= lo && y[k] < lo) {
                p.t4 = at(k, lo);
                break;
            }
    if (p.t3 > p.t2) {
        const LinearSignal sig(t, y);
        p.mean = (sig.integralTo(p.t3) - sig.integralTo(p.t2)) / (p.t3 - p.t2);
    }
    return p;
}

std::string describePulse(const PulseTimes& p, const RequirementSpec& r, const std::string& unit) {
    const double to = 1.0 / parseUnit(unit).to_si;
    auto ms = [](double x) { return std::isfinite(x) ? fmt::format("{:.2f}", x * 1e3) : std::string("none"); };
    std::string levels = r.low_level > 0 ? fmt::format("{:.3g} / {:.3g} {}", r.low_level * to, r.high_level * to, unit)
                                         : fmt::format("{:.3g} {}", r.high_level * to, unit);
    return fmt::format("t1 {}, t2 {}, t3 {}, t4 {} ms at {}{}; mean t2..t3 {}", ms(p.t1), ms(p.t2), ms(p.t3), ms(p.t4),
                       levels, p.cfc > 0 ? fmt::format(", CFC {}", p.cfc) : std::string(", unfiltered"),
                       std::isfinite(p.mean) ? fmt::format("{:.4g} {}", p.mean * to, unit) : std::string("none"));
}

// A pulse requirement: the interval (or the mean) it reads, against lo..hi.
void checkPulse(const Samples& x, Result& out) {
    const auto& r = x.r;
    const PulseTimes p = pulseTimes(r, x.t, x.v, x.ch.unit);
    double v = NAN;
    if (r.kind == "pulse_rise") v = p.t2 - p.t1;
    if (r.kind == "pulse_dwell") v = p.t3 - p.t2;
    if (r.kind == "pulse_fall") v = p.t4 - p.t3;
    if (r.kind == "pulse_mean") {
        v = p.mean;
        out.value_unit = x.ch.unit;
        out.value = v * x.to_display;
        out.lo = r.lo * x.to_display, out.hi = r.hi * x.to_display;
    } else {
        out.value_unit = "ms";
        out.value = v * 1e3;
        out.lo = r.kind == "pulse_dwell" ? r.lo * 1e3 : -INFINITY;
        out.hi = r.hi * 1e3;
    }
    const double lo = r.kind == "pulse_dwell" || r.kind == "pulse_mean" ? r.lo : -INFINITY;
    out.pass = p.problem.empty() && std::isfinite(v) && v >= lo - 1e-12 && v <= r.hi + 1e-12;
    out.detail = p.problem.empty() ? describePulse(p, r, x.ch.unit) : p.problem;
}

Box pulseBox(const RequirementSpec& r, const Result& res, const CaseSpec& cs, const Series& s) {
    std::vector<double> t, v;
    intervalSamples(cs, s, r.channel, t, v);
    const std::string& u = channelSpec(cs, r.channel).unit;
    const PulseTimes p = pulseTimes(r, t, v, u);
    const double lo = toDisplay(r.low_level, u), hi = toDisplay(r.high_level, u);
    double a = p.t1, b = p.t2, y0 = lo, y1 = hi;
    if (r.kind == "pulse_dwell") a = p.t2, b = p.t3, y0 = y1 = hi;
    if (r.kind == "pulse_fall") a = p.t3, b = p.t4;
    if (r.kind == "pulse_mean") a = p.t2, b = p.t3, y0 = res.lo, y1 = res.hi;
    if (!std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
    return RequirementBox{a * 1e3, b * 1e3, y0, y1,
                          std::isfinite(res.lo) ? fmt::format("{}: {:.3g}..{:.3g} {}", r.id, res.lo, res.hi, res.value_unit)
                                                : fmt::format("{}: <= {:.3g} {}", r.id, res.hi, res.value_unit)};
}

// 572.7(b)'s pendulum rule: the speed along the travel stays >= -value_tol
// until other_channel (the head cg's chordal displacement) has fallen back to
// `level` after its maximum.
void checkNoReversal(const Samples& x, Result& out) {
    const auto& r = x.r;
    const ChannelSpec& oc = channelSpec(x.cs, r.other_channel);
    const double oto = 1.0 / parseUnit(oc.unit).to_si;
    const std::vector<double> o = x.inside(r.other_channel);
    const double t_ret = fallingCrossing(x.t, o, r.level);
    out.value_unit = x.ch.unit;
    out.lo = -r.value_tol * x.to_display;
    out.hi = INFINITY;
    if (!std::isfinite(t_ret)) {
        out.value = NAN;
        out.pass = false;
        out.detail = fmt::format(
            "{} never falls back to {:.3g} {} inside the scoring interval (minimum after its peak "
            "{:.3g} {}): the rule cannot be checked",
            r.other_channel, r.level * oto, oc.unit,
            *std::min_element(o.begin() + static_cast<long>(maxIndex(o)), o.end()) * oto, oc.unit);
        return;
    }
    double vmin = INFINITY, t_min = 0, t_rev = NAN;
    for (size_t k = 0; k < x.t.size() && x.t[k] <= t_ret; ++k) {
        if (x.v[k] < vmin) vmin = x.v[k], t_min = x.t[k];
        if (std::isnan(t_rev) && x.v[k] < -r.value_tol) t_rev = x.t[k];
    }
    out.value = vmin * x.to_display;
    out.pass = std::isnan(t_rev);
    out.detail = fmt::format("{} falls back to {:.3g} {} at {:.1f} ms; slowest {} before it {:.3g} {} at {:.1f} ms{}",
                             r.other_channel, r.level * oto, oc.unit, t_ret * 1e3, r.channel, out.value, x.ch.unit,
                             t_min * 1e3,
                             std::isnan(t_rev) ? std::string(": no reversal")
                                               : fmt::format("; reverses at {:.1f} ms", t_rev * 1e3));
}

Box noReversalBox(const RequirementSpec& r, const Result& res, const CaseSpec& cs, const Series& s) {
    std::vector<double> t, o;
    intervalSamples(cs, s, r.other_channel, t, o);
    const double t_ret = fallingCrossing(t, o, r.level);
    if (!std::isfinite(t_ret)) return std::nullopt;
    const std::string& u = channelSpec(cs, r.channel).unit;
    const auto& v = s.get(r.channel).values;
    return RequirementBox{cs.scoring.t_start * 1e3, t_ret * 1e3, res.lo, toDisplay(*std::max_element(v.begin(), v.end()), u),
                          fmt::format("{}: >= {:.3g} {} until {:.1f} ms", r.id, res.lo, u, t_ret * 1e3)};
}

std::vector<RequirementCheckInfo> makeTable() {
    std::vector<RequirementCheckInfo> t;
    t.push_back({"peak_within", checkPeak, [](const RequirementSpec& r, const Result& res, const CaseSpec& cs, const Series&) -> Box {
                     const std::string& u = channelSpec(cs, r.channel).unit;
                     return RequirementBox{cs.scoring.t_start * 1e3, cs.scoring.t_end * 1e3, res.lo, res.hi,
                                           fmt::format("{}: peak {:.3g}..{:.3g} {}", r.id, res.lo, res.hi, u)};
                 }});
    t.push_back({"peak_at_most", checkPeak, [](const RequirementSpec& r, const Result& res, const CaseSpec& cs, const Series&) -> Box {
                     const std::string& u = channelSpec(cs, r.channel).unit;
                     return RequirementBox{cs.scoring.t_start * 1e3, cs.scoring.t_end * 1e3, res.hi, res.hi,
                                           fmt::format("{}: peak <= {:.3g} {}", r.id, res.hi, u)};
                 }});
    t.push_back({"crossing_time",
                 [](const Samples& x, Result& out) {
                     const auto& r = x.r;
                     const double tc = crossingOf(r, x.t, x.v);
                     setTimeLimits(r, out);
                     out.value = tc * 1e3;
                     out.pass = std::isfinite(tc) && std::abs(tc - r.time) <= r.time_tol + 1e-12;
                     out.detail = fmt::format("{} {} {:.3g} {} {}", r.channel, crossingVerb(r), r.level * x.to_display,
                                              x.ch.unit,
                                              std::isfinite(tc) ? fmt::format("at {:.2f} ms", tc * 1e3) : std::string("never"));
                 },
                 [](const RequirementSpec& r, const Result& res, const CaseSpec& cs, const Series&) -> Box {
                     const std::string& u = channelSpec(cs, r.channel).unit;
                     const double lvl = toDisplay(r.level, u);
                     const double span = 0.02 * std::max(1.0, std::abs(lvl));
                     return RequirementBox{res.lo, res.hi, lvl - span, lvl + span,
                                           fmt::format("{}: {:.3g} {} at {:.3g}..{:.3g} ms", r.id, lvl, u, res.lo, res.hi)};
                 }});
    t.push_back({"value_at_crossing",
                 [](const Samples& x, Result& out) {
                     const auto& r = x.r;
                     const ChannelSpec& oc = channelSpec(x.cs, r.other_channel);
                     const double tc = crossingOf(r, x.t, x.inside(r.other_channel));
                     setValueLimits(x, out);
                     if (std::isfinite(tc)) {
                         const double val = interpLinearAt(x.t, x.v, tc);
                         out.value = val * x.to_display;
                         out.pass = std::abs(val - r.value) <= r.value_tol + 1e-12;
                         out.detail = fmt::format("{:.3g} {} when {} {} {:.3g} {} (t = {:.1f} ms)", out.value, x.ch.unit,
                                                  r.other_channel, crossingVerb(r), r.level / parseUnit(oc.unit).to_si,
                                                  oc.unit, tc * 1e3);
                     } else {
                         out.value = std::nan("");
                         out.pass = false;
                         out.detail = fmt::format("{} never reaches {:.3g} {}", r.other_channel,
                                                  r.level / parseUnit(oc.unit).to_si, oc.unit);
                     }
                 },
                 [](const RequirementSpec& r, const Result& res, const CaseSpec& cs, const Series& s) -> Box {
                     // Box at the time the other channel reached its level (whole series).
                     const std::string& u = channelSpec(cs, r.channel).unit;
                     double tc = NAN;
                     const auto& ov = s.get(r.other_channel).values;
                     const size_t from = r.direction == "falling" ? maxIndex(ov) + 1 : 1;
                     for (size_t k = std::max<size_t>(from, 1); k < ov.size(); ++k)
                         if (r.direction == "falling" ? (ov[k] <= r.level && ov[k - 1] > r.level)
                                                      : (ov[k] >= r.level && ov[k - 1] < r.level)) {
                             tc = s.t[k] * 1e3;
                             break;
                         }
                     if (std::isnan(tc)) tc = r.time * 1e3;
                     return RequirementBox{tc - 1.0, tc + 1.0, res.lo, res.hi,
                                           fmt::format("{}: {:.3g}..{:.3g} {}", r.id, res.lo, res.hi, u)};
                 }});
    t.push_back({"peak_time",
                 [](const Samples& x, Result& out) {
                     // The time of the channel's maximum (a table row "max at 60 ms").
                     const size_t imax = maxIndex(x.v);
                     out.value = x.t[imax] * 1e3;
                     setTimeLimits(x.r, out);
                     out.pass = std::abs(x.t[imax] - x.r.time) <= x.r.time_tol + 1e-12;
                     out.detail = fmt::format("maximum {:.4g} {} at {:.1f} ms", x.v[imax] * x.to_display, x.ch.unit,
                                              x.t[imax] * 1e3);
                 },
                 [](const RequirementSpec& r, const Result& res, const CaseSpec& cs, const Series& s) -> Box {
                     // A band: the time window the maximum must fall in, at its height.
                     const std::string& u = channelSpec(cs, r.channel).unit;
                     const auto& y = s.get(r.channel).values;
                     const double top = toDisplay(*std::max_element(y.begin(), y.end()), u);
                     const double span = 0.03 * std::max(1.0, std::abs(top));
                     return RequirementBox{res.lo, res.hi, top - span, top + span,
                                           fmt::format("{}: maximum at {:.3g}..{:.3g} ms", r.id, res.lo, res.hi)};
                 }});
    t.push_back({"value_at_peak",
                 [](const Samples& x, Result& out) {
                     // The channel's value when the other channel is at its maximum.
                     const auto& r = x.r;
                     const ChannelSpec& oc = channelSpec(x.cs, r.other_channel);
                     const auto& ov = x.s.get(r.other_channel).values;
                     size_t imax = 0;
                     bool any = false;
                     for (size_t k = 0; k < x.s.t.size(); ++k)
                         if (insideInterval(x.cs, x.s.t[k]) && (!any || ov[k] > ov[imax])) imax = k, any = true;
                     const double val = x.s.get(r.channel).values[imax];
                     out.value = val * x.to_display;
                     setValueLimits(x, out);
                     out.pass = std::abs(val - r.value) <= r.value_tol + 1e-12;
                     out.detail = fmt::format("{:.3g} {} when {} peaks ({:.4g} {} at {:.1f} ms)", out.value, x.ch.unit,
                                              r.other_channel, ov[imax] / parseUnit(oc.unit).to_si, oc.unit,
                                              x.s.t[imax] * 1e3);
                 },
                 [](const RequirementSpec& r, const Result& res, const CaseSpec& cs, const Series& s) -> Box {
                     const std::string& u = channelSpec(cs, r.channel).unit;
                     const double tp = s.t[maxIndex(s.get(r.other_channel).values)] * 1e3;
                     return RequirementBox{tp - 1.0, tp + 1.0, res.lo, res.hi,
                                           fmt::format("{}: {:.3g}..{:.3g} {} at the {} peak", r.id, res.lo, res.hi, u,
                                                       r.other_channel)};
                 }});
    t.push_back({"peak_target",
                 [](const Samples& x, Result& out) {
                     // The extremum with the target's sign: a published peak (value and
                     // time) reproduced within value_tol and time_tol.
                     const auto& r = x.r;
                     const auto& v = x.v;
                     size_t ipk = 0;
                     for (size_t k = 1; k < v.size(); ++k)
                         if (r.value > 0 ? v[k] > v[ipk] : v[k] < v[ipk]) ipk = k;
                     out.value = v[ipk] * x.to_display;
                     setValueLimits(x, out);
                     const double dv = v[ipk] - r.value, dtp = x.t[ipk] - r.time;
                     out.pass = std::abs(dv) <= r.value_tol + 1e-12 && std::abs(dtp) <= r.time_tol + 1e-12;
                     out.detail = fmt::format(
                         "peak {:.4g} {} at {:.1f} ms; published {:.4g} {} at {:.1f} ms; difference {:+.3g} {} ({:+.1f} %), {:+.1f} ms",
                         out.value, x.ch.unit, x.t[ipk] * 1e3, r.value * x.to_display, x.ch.unit, r.time * 1e3,
                         dv * x.to_display, x.ch.unit, 100.0 * dv / std::abs(r.value), dtp * 1e3);
                 },
                 [](const RequirementSpec& r, const Result& res, const CaseSpec& cs, const Series&) -> Box {
                     // Box: published peak value +/- tolerance at its time +/- tolerance.
                     const std::string& u = channelSpec(cs, r.channel).unit;
                     return RequirementBox{(r.time - r.time_tol) * 1e3, (r.time + r.time_tol) * 1e3, res.lo, res.hi,
                                           fmt::format("{}: {:.4g} {} at {:.0f} ms", r.id, toDisplay(r.value, u), u,
                                                       r.time * 1e3)};
                 }});
    t.push_back({"hic_target",
                 [](const Samples& x, Result& out) {
                     const auto& r = x.r;
                     std::vector<double> g(x.v.size());
                     for (size_t k = 0; k < x.v.size(); ++k) g[k] = x.v[k] / 9.80665;
                     const HicResult h = calcHic(x.t, g, r.window);
                     out.value = h.hic;
                     out.value_unit = "HIC";
                     out.lo = r.value - r.value_tol;
                     out.hi = r.value + r.value_tol;
                     out.pass = std::abs(h.hic - r.value) <= r.value_tol;
                     out.detail = fmt::format("HIC (window <= {:.0f} ms) {:.4g} over {:.1f}-{:.1f} ms; published {:.4g}",
                                              r.window * 1e3, h.hic, h.t1 * 1e3, h.t2 * 1e3, r.value);
                 },
                 [](const RequirementSpec&, const Result&, const CaseSpec&, const Series&) -> Box { return std::nullopt; }});
    for (const char* k : {"pulse_rise", "pulse_dwell", "pulse_fall", "pulse_mean"}) t.push_back({k, checkPulse, pulseBox});
    t.push_back({"no_reversal_before_return", checkNoReversal, noReversalBox});
    return t;
}

}  // namespace

std::vector<double> RequirementSamples::inside(const std::string& channel) const {
    std::vector<double> o;
    const auto& ov = s.get(channel).values;
    for (size_t k = 0; k < s.t.size(); ++k)
        if (insideInterval(cs, s.t[k])) o.push_back(ov[k]);
    return o;
}

const std::vector<RequirementCheckInfo>& getRequirementCheckTable() {
    static const std::vector<RequirementCheckInfo> t = makeTable();
    return t;
}

const RequirementCheckInfo& findRequirementCheck(const std::string& kind) {
    for (const auto& k : getRequirementCheckTable())
        if (k.kind == kind) return k;
    throw std::invalid_argument("unknown requirement kind '" + kind + "'");
}

RequirementResult checkRequirement(const RequirementSpec& r, const CaseSpec& cs, const Series& s) {
    RequirementResult out;
    out.id = r.id;
    out.kind = r.kind;
    out.channel = r.channel;
    out.text = r.text;
    out.origin = r.origin;
    out.role = r.role;
    out.role_reason = r.role_reason;
    const RequirementCheckInfo& info = findRequirementCheck(r.kind);
    const ChannelSpec& ch = channelSpec(cs, r.channel);
    out.unit = ch.unit;
    RequirementSamples x{r, cs, s, ch, 1.0 / parseUnit(ch.unit).to_si, {}, {}};
    // Only the scoring interval counts.
    const auto& y = s.get(r.channel).values;
    for (size_t k = 0; k < s.t.size(); ++k)
        if (insideInterval(cs, s.t[k])) {
            x.t.push_back(s.t[k]);
            x.v.push_back(y[k]);
        }
    info.check(x, out);
    return out;
}

}  // namespace neckval
