#include "score/compare.h"

namespace neckval {

ChannelComparison compareChannel(const std::vector<double>& grid, std::vector<double> ref, std::vector<double> sim,
                                 const CompareSettings& settings) {
    ChannelComparison c;
    if (settings.cfc > 0) {
        ref = filterCfc(ref, settings.dt, settings.cfc, settings.filter);
        sim = filterCfc(sim, settings.dt, settings.cfc, settings.filter);
    }
    c.iso = calcIso18571(grid, ref, sim);
    c.sprague_geers = calcSpragueGeers(grid, ref, sim);
    c.rms_error = calcRmsError(ref, sim);
    c.normalised_rms = calcNormalisedRms(ref, sim);
    c.sim_peak = findPeak(grid, sim);
    c.ref_peak = findPeak(grid, ref);
    c.t = grid;
    c.ref = std::move(ref);
    c.sim = std::move(sim);
    return c;
}

std::vector<std::size_t> findSamplesInside(const std::vector<double>& t, double t0, double t1) {
    std::vector<std::size_t> idx;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] >= t0 - 1e-12 && t[k] <= t1 + 1e-12) idx.push_back(k);
    return idx;
}

}  // namespace neckval
