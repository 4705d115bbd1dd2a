// One scoring path: a simulated channel against its reference, both sampled
// on one uniform grid, optionally CFC-filtered first, then ISO/TS 18571,
// Sprague & Geers, RMS and peaks. The run, the diagnosis' before/after and
// held-out scores and the `compare` verb all score through compareChannel,
// so the same pair gets the same score everywhere.
#pragma once
#include <cstddef>
#include <vector>

#include "score/iso18571.h"
#include "score/metrics.h"
#include "signal/cfc.h"

namespace neckval {

struct CompareSettings {
    int cfc = 0;  // 0: no filter; else the CFC class applied to both signals
    CfcVariant filter = CfcVariant::SaeJ211;
    double dt = 0;  // s, the grid's step (used by the filter)
};

struct ChannelComparison {
    std::vector<double> t;         // s, the grid
    std::vector<double> ref, sim;  // as scored (filtered if cfc > 0), SI
    Iso18571Result iso;
    SpragueGeers sprague_geers{};
    double rms_error = 0;       // SI
    double normalised_rms = 0;  // RMS error / peak |reference|
    Peak sim_peak{}, ref_peak{};
};

// ref and sim sampled on `grid` (s, uniform). Throws as the metrics do
// (e.g. Sprague & Geers for a signal that is identically zero).
ChannelComparison compareChannel(const std::vector<double>& grid, std::vector<double> ref, std::vector<double> sim,
                                 const CompareSettings& settings);

// The indices of the samples of t inside [t0, t1] (1e-12 s slack): the
// scoring grid of a simulated series.
std::vector<std::size_t> findSamplesInside(const std::vector<double>& t, double t0, double t1);

}  // namespace neckval
