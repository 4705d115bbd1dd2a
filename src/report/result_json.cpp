// result.json: a case's definitions, scores, requirements and provenance
// (no wall-clock times, so it is byte-identical across runs and threads).
#include "report/report.h"
#include "pipeline/peer_scores.h"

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

// Per channel (case order): mean, min, max and each run's R.
json runScoresJson(const CaseSpec& cs, const std::vector<RunChannelScore>& scores) {
    json out = json::object();
    for (const auto& ch : cs.channels) {
        json runs = json::object();
        double sum = 0, lo = HUGE_VAL, hi = -HUGE_VAL;
        for (const auto& s : scores)
            if (s.channel == ch.name) {
                runs[s.run] = num(s.r);
                sum += s.r, lo = std::min(lo, s.r), hi = std::max(hi, s.r);
            }
        if (runs.empty()) continue;
        out[ch.name] = {{"mean", num(sum / runs.size())}, {"min", num(lo)}, {"max", num(hi)}, {"runs", runs}};
    }
    return out;
}

// The parameter set a variant applies (io/param_set.h), or null.
const AppliedParamSet* findParamSet(const CaseSpec& cs, const std::string& variant) {
    for (const auto& v : cs.variants)
        if (v.name == variant && v.param_set) return &*v.param_set;
    return nullptr;
}

// A variant's [injury] outputs (pipeline/injury_outputs.h): informational.
json injuryJson(const CaseSpec& cs, const InjuryOutputs& io) {
    json j;
    j["role"] = "informational (model predictions; no requirement reads them)";
    j["sign_convention"] =
        "SAE J211 upper neck: the load the neck applies to the head, head axes x forward, y right, z down; Fz > 0 "
        "tension, My > 0 flexion (the neck's moment on a flexed head), Mx > 0 rolls the head toward its right (a head "
        "bent toward its left shoulder); moments about the occipital condyles";
    json filters = json::array();
    for (const auto& f : io.filters)
        filters.push_back({{"role", f.role}, {"channel", f.channel}, {"cfc_prescribed", f.prescribed}, {"cfc_applied", f.applied ? f.prescribed : 0}, {"note", f.note}});
    j["filters"] = filters;
    j["filter_source"] = "SAE J211-1 Table 1 channel classes as FMVSS 208 S6.6 prescribes them: head acceleration CFC 1000, neck forces CFC 1000, neck moments CFC 600, Nij channels CFC 600";
    if (io.has_hic) {
        auto hic = [](const HicResult& h) { return json{{"value", num(h.hic)}, {"t1_ms", num(h.t1 * 1e3)}, {"t2_ms", num(h.t2 * 1e3)}, {"max_window_ms", num(h.window_max * 1e3)}, {"mean_accel_g", num(h.mean_accel_g)}}; };
        j["head_accel_channels"] = cs.injury.head_accel;
        j["hic15"] = hic(io.hic15);
        j["hic36"] = hic(io.hic36);
        j["hic_units"] = "HIC from the resultant head cg acceleration in g (9.80665 m/s^2) and time in s, whole run";
        j["head_accel_peak"] = {{"value_g", num(io.head_accel_peak_g)}, {"time_ms", num(io.head_accel_peak_time * 1e3)}};
    }
    json neck = json::object();
    for (const auto& p : io.neck)
        neck[p.name] = {{"value", num(p.value)}, {"unit", p.unit}, {"time_ms", num(p.time * 1e3)}, {"channel", p.channel}, {"cfc_applied", p.cfc}, {"at_end_of_run", p.at_end}};
    j["upper_neck"] = neck;
    if (io.has_nij)
        j["nij"] = {{"max", num(io.nij_max)}, {"mode", io.nij_mode}, {"time_ms", num(io.nij_time * 1e3)}, {"NTE", num(io.nte)}, {"NTF", num(io.ntf)}, {"NCE", num(io.nce)}, {"NCF", num(io.ncf)}, {"intercept_set", io.intercept_set}, {"intercepts", {{"tension_N", io.intercepts.tension_N}, {"compression_N", io.intercepts.compression_N}, {"flexion_Nm", io.intercepts.flexion_Nm}, {"extension_Nm", io.intercepts.extension_Nm}, {"condyle_offset_m", io.intercepts.condyle_offset_m}}}, {"condyle_offset_source", cs.injury.condyle_offset_origin.source}, {"label", io.nij_label}};
    else
        j["nij"] = nullptr;
    if (!io.note.empty()) j["note"] = io.note;
    return j;
}

}  // namespace

json makeResultJson(const CaseResult& r) {
    const CaseSpec& cs = r.spec;
    json j;
    j["case"] = cs.id;
    j["title"] = cs.title;
    // [case] default_variant: the variant simulate, sweep, diagnose and calibrate use without --variant (null: none set).
    j["default_variant"] = cs.default_variant.empty() ? json(nullptr) : json(cs.default_variant);
    j["seed"] = cs.seed;
    j["model"] = {{"id", cs.model.id}, {"file", cs.model_file}, {"title", cs.model.title}};
    j["input"] = {{"file", cs.input.file}, {"column", cs.input.column}, {"provenance", provenanceJson(cs.input.origin)}, {"sign_convention", cs.input.sign_convention}};
    for (const auto& x : cs.input.extra)
        j["input"]["extra"].push_back({{"motion", x.motion}, {"file", x.file}, {"column", x.column}, {"axis", x.axis}, {"pivot", x.pivot}, {"variants", x.variants}, {"provenance", provenanceJson(x.origin)}, {"sign_convention", x.sign_convention}});
    j["reference"] = {{"file", cs.reference.file}, {"label", cs.reference.label}, {"provenance", provenanceJson(cs.reference.origin)}};
    if (!cs.series.empty()) {
        // The severity series' peaks (the report's summary table): each
        // variant's maximum against the measured runs' range.
        json peaks = json::array();
        for (const auto& name : cs.series_peaks) {
            const ChannelSpec& ch = channelOf(cs, name);
            json runs = nullptr;
            double lo = HUGE_VAL, hi = -HUGE_VAL;
            int n = 0;
            for (const auto& run : r.runs)
                if (run.has(name)) {
                    const double pk = toDisplay(findPeakIn(run.time(), run.column(name).values, cs.scoring.t_start, cs.scoring.t_end).value, ch.unit);
                    lo = std::min(lo, pk), hi = std::max(hi, pk), ++n;
                }
            if (n) runs = {{"min", num(lo)}, {"max", num(hi)}, {"n", n}};
            json vars = json::object();
            for (const auto& v : r.variants)
                if (v.ok) {
                    vars[safeName(v.variant)] = num(toDisplay(findPeakIn(v.series.t, v.series.get(name).values, cs.scoring.t_start, cs.scoring.t_end).value, ch.unit));
                }
            peaks.push_back({{"channel", name}, {"unit", ch.unit}, {"definition", "value of largest magnitude in the scoring interval, sign kept"}, {"measured_runs", runs}, {"model", vars}});
        }
        j["series"] = {{"name", cs.series}, {"severity", cs.severity}, {"peaks", peaks}};
    }
    j["scored"] = r.has_reference;  // a case without a reference is run and reported, never scored
    if (!r.ceiling.empty())
        j["human_ceiling"] = {{"method",
                               "ISO/TS 18571 R of each measured run against the pointwise mean of the "
                               "other runs (leave one out), scoring interval and filter of the case"},
                              {"channels", runScoresJson(cs, r.ceiling)}};
    j["settings"] = {{"t_end_s", num(cs.sim.t_end)}, {"output_dt_s", num(cs.sim.output_dt)}, {"integrator", cs.sim.integrator}, {"accuracy", num(cs.sim.accuracy)}, {"interval_s", {num(cs.scoring.t_start), num(cs.scoring.t_end)}}, {"cfc", cs.scoring.cfc}, {"filter", cs.scoring.cfc ? cs.scoring.filter_variant : "none"}, {"iso18571", describeIso18571Settings({})}};
    json channels = json::array();
    for (const auto& c : cs.channels)
        channels.push_back({{"name", c.name}, {"unit", c.unit}, {"quantity", c.quantity}, {"compared", c.compare}, {"sign_convention", c.convention}});
    j["channels"] = channels;
    json vars = json::array();
    for (const auto& v : r.variants) {
        json jv;
        jv["name"] = v.variant;
        jv["description"] = v.description;
        if (const AppliedParamSet* ps = findParamSet(cs, v.variant))
            jv["parameter_set"] = {{"file", ps->file}, {"name", ps->name}, {"fitted_on", ps->fitted_on}, {"values", ps->values}, {"code_version", ps->code_version}, {"created", ps->created}};
        jv["ok"] = v.ok;
        if (!v.ok) jv["failure"] = v.failure;
        jv["steps"] = v.stats.steps;
        jv["evaluations"] = v.stats.evaluations;
        if (const auto& eq = v.equilibrium)
            jv["initial_state"] = {{"kind", "gravity_equilibrium"},
                                   {"method", "Newton on the generalized forces at u = 0 (model/equilibrium.h)"},
                                   {"converged", eq->converged},
                                   {"iterations", eq->iterations},
                                   {"residual_force_N", num(eq->residual_force)},
                                   {"residual_moment_N_m", num(eq->residual_moment)},
                                   {"residual_accel", num(eq->residual_accel)},
                                   {"body", eq->head},
                                   {"rotation_from_nominal_deg", num(fromSI(eq->head_rotation, "deg"))},
                                   {"displacement_from_nominal_mm", num(fromSI(eq->head_displacement, "mm"))},
                                   {"text", eq->describe()}};
        json scores = json::array();
        for (const auto& s : v.scores) {
            scores.push_back({{"channel", s.channel}, {"unit", s.unit}, {"samples", s.samples}, {"iso18571", {{"corridor", num(s.iso.corridor)}, {"phase", num(s.iso.phase)}, {"magnitude", num(s.iso.magnitude)}, {"slope", num(s.iso.slope)}, {"total", num(s.iso.total)}, {"grade", s.iso.grade}, {"shift_ms", num(s.iso.shift_s * 1e3)}}}, {"sprague_geers", {{"M", num(s.sprague_geers.M)}, {"P", num(s.sprague_geers.P)}, {"C", num(s.sprague_geers.C)}}}, {"rms_error", num(toDisplay(s.rms_error, s.unit))}, {"normalised_rms", num(s.normalised_rms)}, {"corridors", [&] {
                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                     json a = json::array();
                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                     for (const auto& c : s.corridors)
                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                         a.push_back({{"method", c.method}, {"fraction_inside", num(c.fraction_inside)}, {"mean_normalised_exceedance", num(c.mean_exceedance)}});
                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                     return a;
                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                                 }()},
                              {"peak", {{"sim", num(toDisplay(s.sim_peak.value, s.unit))}, {"sim_time_ms", num(s.sim_peak.time * 1e3)}, {"ref", num(toDisplay(s.ref_peak.value, s.unit))}, {"ref_time_ms", num(s.ref_peak.time * 1e3)}}}});
            if (const PeerComparison* pc = findPeerComparison(v.peer_scores, s.channel))
                scores.back()["peer"] = formatPeerJson(*pc);
        }
        jv["scores"] = scores;
        json reqs = json::array();
        for (const auto& q : v.requirements)
            reqs.push_back({{"id", q.id}, {"kind", q.kind}, {"channel", q.channel}, {"text", q.text}, {"pass", q.pass}, {"value", num(q.value)}, {"lo", num(q.lo)}, {"hi", num(q.hi)}, {"unit", q.value_unit}, {"detail", q.detail}, {"role", q.role}, {"role_reason", q.role_reason}, {"provenance", provenanceJson(q.origin)}});
        jv["requirements"] = reqs;
        if (!v.run_scores.empty()) jv["per_run_scores"] = runScoresJson(cs, v.run_scores);
        if (!v.own_input_scores.empty())
            jv["own_input_run_scores"] = {
                {"method",
                 "the variant driven by each run's own input ([reference] run_inputs), ISO/TS 18571 R "
                 "against that run"},
                {"channels", runScoresJson(cs, flattenRunScores(v.own_input_scores))}};
        json keys = json::object();
        if (v.ok)
            for (const auto& c : v.series.channels) {
                size_t imax = 0, imin = 0;
                for (size_t k = 1; k < c.values.size(); ++k) {
                    if (c.values[k] > c.values[imax]) imax = k;
                    if (c.values[k] < c.values[imin]) imin = k;
                }
                // Spread: the time span of the samples within 0.1 % of the
                // channel's largest magnitude of the extreme (the regression
                // tolerance's scale): the extreme's time is defined only to it
                // (a plateau, a flat top, two near-equal peaks).
                double big = 0;
                for (double x : c.values) big = std::max(big, std::abs(x));
                double t0x = HUGE_VAL, t1x = -HUGE_VAL, t0n = HUGE_VAL, t1n = -HUGE_VAL;
                for (size_t k = 0; k < c.values.size(); ++k) {
                    const double tk = v.series.t[k];
                    if (c.values[imax] - c.values[k] <= 1e-3 * big) t0x = std::min(t0x, tk), t1x = std::max(t1x, tk);
                    if (c.values[k] - c.values[imin] <= 1e-3 * big) t0n = std::min(t0n, tk), t1n = std::max(t1n, tk);
                }
                keys[c.name] = {{"unit", c.unit}, {"max", num(toDisplay(c.values[imax], c.unit))}, {"max_time_ms", num(v.series.t[imax] * 1e3)}, {"max_spread_ms", num((t1x - t0x) * 1e3)}, {"min", num(toDisplay(c.values[imin], c.unit))}, {"min_time_ms", num(v.series.t[imin] * 1e3)}, {"min_spread_ms", num((t1n - t0n) * 1e3)}};
            }
        jv["key_values"] = keys;
        if (v.ok && v.injury.present) jv["injury"] = injuryJson(cs, v.injury);
        vars.push_back(jv);
    }
    j["variants"] = vars;
    return j;
}

}  // namespace neckval
