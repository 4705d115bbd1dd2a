#include "pipeline/run_case.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>

#include "io/parallel.h"
#include "io/param_range.h"
#include "io/spec_io.h"
#include "io/units.h"
#include "model/builder.h"
#include "score/compare.h"
#include "score/injury.h"
#include "signal/cfc.h"
#include "signal/corridor.h"
#include "signal/resample.h"

namespace neckval {
int VariantResult::requirementsPassed() const {
    int n = 0;
    for (const auto& r : requirements) n += r.pass;
    return n;
}

std::vector<std::string> listVariants(const CaseSpec& cs) {
    std::vector<std::string> out;
    for (const auto& v : cs.variants) out.push_back(v.name);
    if (out.empty()) out.push_back("");
    return out;
}

CompareSettings compareSettingsOf(const CaseSpec& cs) {
    CompareSettings c;
    c.cfc = cs.scoring.cfc;
    c.filter = cs.scoring.filter_variant.find("ISO") != std::string::npos ? CfcVariant::Iso6487 : CfcVariant::SaeJ211;
    c.dt = cs.sim.output_dt;
    return c;
}

ChannelComparison scoreSeriesChannel(const CaseSpec& cs, const Series& s, const std::string& name,
                                     const std::vector<double>& ref_t, const std::vector<double>& ref_y, double t0,
                                     double t1) {
    const std::vector<size_t> idx = findSamplesInside(s.t, t0, t1);
    std::vector<double> grid, sim;
    const auto& sv = s.get(name).values;
    for (size_t k : idx) {
        grid.push_back(s.t[k]);
        sim.push_back(sv[k]);
    }
    std::vector<double> ref = interpLinear(ref_t, ref_y, grid);
    return compareChannel(grid, std::move(ref), std::move(sim), compareSettingsOf(cs));
}

VariantResult runVariant(const CaseSpec& cs, const CsvTable* reference, const std::string& variant,
                         const std::vector<std::string>& sets, const std::vector<CsvTable>* corridors) {
    return runVariant(cs, loadDrive(cs), reference, variant, sets, corridors);
}

VariantResult runVariant(const CaseSpec& cs, const BaseDrive& drive, const CsvTable* reference,
                         const std::string& variant, const std::vector<std::string>& sets,
                         const std::vector<CsvTable>* corridors) {
    VariantResult vr;
    vr.variant = variant;
    if (!variant.empty()) vr.description = cs.variant(variant).description;
    try {
        const ModelSpec m = applySets(cs.modelFor(variant), sets);
        SimbodyModel model(m, drive);
        if (const EquilibriumReport* eq = model.getEquilibriumReport()) vr.equilibrium = *eq;
        vr.series = simulate(model, cs.sim, cs.channels, &vr.stats);
        vr.ok = true;
    } catch (const SimulationError& e) {
        vr.failure = e.what();
        return vr;
    }
    for (const auto& r : cs.requirements)
        if (r.appliesTo(variant)) vr.requirements.push_back(checkRequirement(r, cs, vr.series));
    vr.injury = computeInjuryOutputs(cs.injury, vr.series);
    if (!reference) return vr;

    // Scored on the simulation's output samples inside the interval.
    const auto& rt = reference->time();
    const double t0 = std::max(cs.scoring.t_start, rt.front()), t1 = std::min(cs.scoring.t_end, rt.back());
    for (const auto& ch : cs.channels) {
        if (!ch.compare) continue;
        if (!reference->has(ch.name))
            throw CsvError(reference->path + ": no column '" + ch.name + "' for compared channel '" +
                           ch.name + "' of " + cs.path);
        const CsvColumn& rc = reference->column(ch.name);
        try {
            parseUnitExpecting(rc.unit.text, ch.si_unit);
        } catch (const std::invalid_argument& e) {
            throw CsvError(reference->path + ": column '" + ch.name + "': " + e.what());
        }
        const ChannelComparison cmp = scoreSeriesChannel(cs, vr.series, ch.name, rt, rc.values, t0, t1);
        const std::vector<double>& grid = cmp.t;
        const std::vector<double>& ref = cmp.ref;
        ChannelScore sc;
        sc.channel = ch.name;
        sc.unit = ch.unit;
        sc.samples = static_cast<int>(grid.size());
        sc.iso = cmp.iso;
        sc.sprague_geers = cmp.sprague_geers;
        sc.rms_error = cmp.rms_error;
        sc.normalised_rms = cmp.normalised_rms;
        sc.sim_peak = cmp.sim_peak;
        sc.ref_peak = cmp.ref_peak;
        // Corridors: fraction of the interval inside, exceedance outside
        // normalised by the local width (signal/corridor.h).
        if (corridors)
            for (size_t k = 0; k < corridors->size(); ++k) {
                const CsvTable& ct = (*corridors)[k];
                const std::string lo = ch.name + "_lower", hi = ch.name + "_upper";
                if (!ct.has(lo) || !ct.has(hi)) continue;
                Corridor c;
                c.t = grid;
                c.lower = interpLinear(ct.time(), ct.column(lo).values, grid);
                c.upper = interpLinear(ct.time(), ct.column(hi).values, grid);
                c.mean = ref;
                c.method = cs.reference.corridors[k].method;
                const CorridorScore cscore = scoreAgainstCorridor(c, cmp.sim);
                sc.corridors.push_back({c.method, cscore.fraction_inside, cscore.mean_normalised_exceedance});
            }
        vr.scores.push_back(sc);
    }
    vr.peer_scores = scoreBesidePeers(cs, vr.series, *reference);
    return vr;
}

std::vector<CaseResult> runCases(const std::vector<CaseRequest>& requests, int jobs,
                                 const ProgressFn& progress) {
    std::vector<CaseResult> results(requests.size());
    struct Task {
        size_t c, v;
        int run;  // >= 0: driven by that run's own input
    };
    std::vector<Task> tasks;
    for (size_t c = 0; c < requests.size(); ++c) {
        CaseResult& cr = results[c];
        cr.spec = requests[c].spec;
        // Every file once; a bad one stops the run before any simulation.
        static_cast<CaseData&>(cr) = loadCaseData(cr.spec);
        cr.ceiling = scoreHumanCeiling(cr.spec, cr.runs);
        const auto names = requests[c].variants.empty() ? listVariants(cr.spec) : requests[c].variants;
        cr.variants.resize(names.size());
        for (size_t v = 0; v < names.size(); ++v) {
            cr.variants[v].variant = names[v];
            tasks.push_back({c, v, -1});
            const auto& riv = cr.spec.reference.run_input_variants;
            if (std::find(riv.begin(), riv.end(), names[v]) == riv.end()) continue;
            for (size_t k = 0; k < cr.spec.reference.run_inputs.size(); ++k)
                if (!cr.spec.reference.run_inputs[k].empty()) tasks.push_back({c, v, static_cast<int>(k)});
        }
    }
    // Longest first (estimated by bodies x simulated time), so that no
    // worker is left with a 10-body run while the others idle; each result
    // goes to its own slot, so the order cannot change a result.
    std::vector<double> cost(tasks.size(), 0.0);
    for (size_t i = 0; i < tasks.size(); ++i) {
        const CaseSpec& cs = results[tasks[i].c].spec;
        try {
            const auto& v = results[tasks[i].c].variants[tasks[i].v].variant;
            cost[i] = static_cast<double>(cs.modelFor(v).bodies.size()) * cs.sim.t_end;
        } catch (...) {  // an unknown variant fails in runVariant, with its message
        }
    }
    std::vector<size_t> order(tasks.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return cost[a] > cost[b]; });
    std::mutex mu;
    int done = 0;
    std::vector<std::vector<RunChannelScore>> ownScores(tasks.size());
    std::vector<std::string> ownFailures(tasks.size());
    parallelFor(order.size(), jobs, [&](size_t o) {
        const Task& task = tasks[order[o]];
        CaseResult& cr = results[task.c];
        if (task.run >= 0) {
            // Its own slot: the variant's main task writes `slot` meanwhile.
            VariantResult own = runVariant(cr.run_input_specs[static_cast<size_t>(task.run)],
                                           cr.run_input_drives[static_cast<size_t>(task.run)], nullptr,
                                           cr.variants[task.v].variant, {}, nullptr);
            if (own.ok) ownScores[order[o]] = scoreAgainstRuns(cr.spec, own.series, cr.runs, task.run);
            own.driven_by_run = runNames(cr.spec)[static_cast<size_t>(task.run)];
            const std::lock_guard<std::mutex> lock(mu);
            ++done;
            if (progress) progress(done, static_cast<int>(tasks.size()), cr.spec, own);
            ownFailures[order[o]] = own.failure;
            return;
        }
        VariantResult& slot = cr.variants[task.v];
        slot = runVariant(cr.spec, cr.drive, cr.has_reference ? &cr.reference : nullptr, slot.variant, {}, &cr.corridors);
        if (slot.ok) slot.run_scores = scoreAgainstRuns(cr.spec, slot.series, cr.runs);
        const std::lock_guard<std::mutex> lock(mu);
        ++done;
        if (progress) progress(done, static_cast<int>(tasks.size()), cr.spec, slot);
    });
    for (size_t i = 0; i < tasks.size(); ++i) {
        if (tasks[i].run < 0) continue;
        VariantResult& slot = results[tasks[i].c].variants[tasks[i].v];
        slot.own_input_scores.resize(results[tasks[i].c].runs.size());
        slot.own_input_failures.resize(results[tasks[i].c].runs.size());
        slot.own_input_scores[static_cast<size_t>(tasks[i].run)] = std::move(ownScores[i]);
        slot.own_input_failures[static_cast<size_t>(tasks[i].run)] = std::move(ownFailures[i]);
    }
    return results;
}

ModelSpec applySets(ModelSpec m, const std::vector<std::string>& sets) {
    for (const auto& s : sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos)
            throw std::invalid_argument("--set '" + s + "': expected PARAM=VALUE [UNIT], e.g. HN.kl1=3.0 N m/deg");
        const std::string name = s.substr(0, eq);
        const std::string rest = s.substr(eq + 1);
        const auto it = m.params.find(name);
        if (it == m.params.end()) m.setParam(name, 0, {});  // throws, listing the parameters
        char* end = nullptr;
        const double v = std::strtod(rest.c_str(), &end);
        if (end == rest.c_str() || !std::isfinite(v))
            throw std::invalid_argument("--set '" + s + "': '" + rest + "' is not a number");
        std::string unit(end);
        while (!unit.empty() && unit.front() == ' ') unit.erase(unit.begin());
        if (unit.empty()) unit = it->second.si_unit;
        Unit u;
        try {
            u = parseUnitExpecting(unit, it->second.si_unit);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument("--set '" + s + "': " + e.what());
        }
        const std::string range = paramRangeProblem(m, name, {v * u.to_si});
        if (!range.empty())
            throw std::invalid_argument("--set '" + s + "': " + name + " = " +
                                        formatSi({v * u.to_si}, it->second.si_unit) + "; " + range);
        m.setParam(name, v * u.to_si, {"setting", "--set " + s});
    }
    return m;
}

}  // namespace neckval
