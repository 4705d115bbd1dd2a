#include "pipeline/run_scores.h"

#include <algorithm>
#include <filesystem>

#include "score/iso18571.h"
#include "signal/cfc.h"
#include "signal/resample.h"

namespace neckval {
namespace {

constexpr size_t kMinRuns = 3;

// R of `cmp` against `ref`, both on `grid` (uniform, spacing dt), after the
// case's filter.
double scoreOnGrid(const CaseSpec& cs, const std::vector<double>& grid, std::vector<double> ref,
                   std::vector<double> cmp) {
    if (cs.scoring.cfc > 0) {
        const double dt = grid[1] - grid[0];
        const CfcVariant fv = cs.scoring.filter_variant.find("ISO") != std::string::npos ? CfcVariant::Iso6487
                                                                                          : CfcVariant::SaeJ211;
        ref = filterCfc(ref, dt, cs.scoring.cfc, fv);
        cmp = filterCfc(cmp, dt, cs.scoring.cfc, fv);
    }
    return calcIso18571(grid, ref, cmp).total;
}

// The samples of t inside the scoring interval (and inside [lo, hi]).
std::vector<size_t> inInterval(const CaseSpec& cs, const std::vector<double>& t, double lo, double hi) {
    std::vector<size_t> idx;
    const double t0 = std::max(cs.scoring.t_start, lo), t1 = std::min(cs.scoring.t_end, hi);
    for (size_t k = 0; k < t.size(); ++k)
        if (t[k] >= t0 - 1e-12 && t[k] <= t1 + 1e-12) idx.push_back(k);
    return idx;
}

}  // namespace

std::vector<std::string> runNames(const CaseSpec& cs) {
    std::vector<std::string> out;
    for (const auto& f : cs.reference.runs) out.push_back(std::filesystem::path(f).stem().string());
    return out;
}

std::vector<RunChannelScore> scoreHumanCeiling(const CaseSpec& cs, const std::vector<CsvTable>& runs) {
    std::vector<RunChannelScore> out;
    const auto names = runNames(cs);
    for (const auto& ch : cs.channels) {
        if (!ch.compare) continue;
        std::vector<size_t> have;
        for (size_t k = 0; k < runs.size(); ++k)
            if (runs[k].has(ch.name)) have.push_back(k);
        if (have.size() < kMinRuns) continue;
        for (size_t k : have) {
            const auto& tk = runs[k].time();
            const auto idx = inInterval(cs, tk, tk.front(), tk.back());
            if (idx.size() < 3) continue;
            std::vector<double> grid, own, others(idx.size(), 0.0);
            for (size_t i : idx) {
                grid.push_back(tk[i]);
                own.push_back(runs[k].column(ch.name).values[i]);
            }
            for (size_t j : have) {
                if (j == k) continue;
                const auto y = interpLinear(runs[j].time(), runs[j].column(ch.name).values, grid);
                for (size_t i = 0; i < grid.size(); ++i) others[i] += y[i] / static_cast<double>(have.size() - 1);
            }
            out.push_back({names[k], ch.name, scoreOnGrid(cs, grid, others, own)});
        }
    }
    return out;
}

std::vector<RunChannelScore> scoreAgainstRuns(const CaseSpec& cs, const Series& sim, const std::vector<CsvTable>& runs) {
    std::vector<RunChannelScore> out;
    const auto names = runNames(cs);
    for (const auto& ch : cs.channels) {
        if (!ch.compare) continue;
        const auto& sv = sim.get(ch.name).values;
        for (size_t k = 0; k < runs.size(); ++k) {
            if (!runs[k].has(ch.name)) continue;
            const auto& tk = runs[k].time();
            const auto idx = inInterval(cs, sim.t, tk.front(), tk.back());
            if (idx.size() < 3) continue;
            std::vector<double> grid, s;
            for (size_t i : idx) {
                grid.push_back(sim.t[i]);
                s.push_back(sv[i]);
            }
            out.push_back({names[k], ch.name, scoreOnGrid(cs, grid, interpLinear(tk, runs[k].column(ch.name).values, grid), s)});
        }
    }
    return out;
}

}  // namespace neckval
