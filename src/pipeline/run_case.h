// Running a case: every requested variant is simulated, scored against the
// case's reference (ISO/TS 18571, Sprague & Geers, RMS, peaks) and checked
// against its published requirements. Pure orchestration: Simbody is
// reached only through model/ and sim/, metrics only through score/.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/csv.h"
#include "model/equilibrium.h"
#include "model/series.h"
#include "model/spec.h"
#include "pipeline/case_data.h"
#include "pipeline/injury_outputs.h"
#include "pipeline/peer_scores.h"
#include "pipeline/run_scores.h"
#include "score/compare.h"
#include "score/iso18571.h"
#include "score/metrics.h"
#include "sim/simulate.h"

namespace neckval {

struct ChannelScore {
    std::string channel, unit;  // display unit of the peaks below
    Iso18571Result iso;
    SpragueGeers sprague_geers{};
    double rms_error = 0;         // SI
    double normalised_rms = 0;    // RMS error / peak |reference|
    Peak sim_peak{}, ref_peak{};  // SI value, s
    int samples = 0;
    struct CorridorResult {
        std::string method;
        double fraction_inside, mean_exceedance;
    };
    std::vector<CorridorResult> corridors;  // one per reference corridor
};

struct RequirementResult {
    std::string id, kind, channel, text, unit;
    bool pass = false;
    double value = 0;        // what the simulation gave (display unit, or ms for times)
    double lo = 0, hi = 0;   // the accepted range, same unit
    std::string value_unit;  // unit of value/lo/hi
    std::string detail;
    std::string role, role_reason;  // RequirementSpec's: gating, calibration, informational
    Provenance origin;
};

struct VariantResult {
    std::string variant, description;
    bool ok = false;
    std::string failure;  // set when the simulation failed
    Series series;
    SimulationStats stats;
    std::vector<ChannelScore> scores;
    std::vector<RequirementResult> requirements;
    std::vector<RunChannelScore> run_scores;  // against each measured run (run_scores.h)
    // Driven by each run's own input (reference.run_inputs) and scored
    // against that run: one slot per run (empty where the run has no
    // input or the variant is not in run_input_variants).
    std::vector<std::vector<RunChannelScore>> own_input_scores;
    std::vector<std::string> own_input_failures;   // parallel; a failed simulation's message
    std::string driven_by_run;                     // set on the progress report of a run-input simulation
    std::vector<PeerComparison> peer_scores;       // beside other models' published scores (peer_scores.h)
    InjuryOutputs injury;                          // the case's [injury] outputs (injury_outputs.h); informational
    std::optional<EquilibriumReport> equilibrium;  // the start from the gravity equilibrium, if the variant asks for it
    int requirementsPassed() const;
};

// A case's run: its data as loaded once (the drive, reference, runs,
// corridors: pipeline/case_data.h) and every variant's result.
struct CaseResult : CaseData {
    CaseSpec spec;
    std::vector<RunChannelScore> ceiling;  // each run against the mean of the others (run_scores.h)
    std::vector<VariantResult> variants;
};

// The variants a run covers: all of the case's, in file order (or one
// empty-named run for a case without variants).
std::vector<std::string> listVariants(const CaseSpec& cs);

// Simulates and scores one variant on the case's drive as loaded
// (CaseData::drive). Never throws for a simulation failure: the result
// carries ok = false and the diagnostic.
VariantResult runVariant(const CaseSpec& cs, const BaseDrive& drive, const CsvTable* reference,
                         const std::string& variant, const std::vector<std::string>& sets = {},
                         const std::vector<CsvTable>* corridors = nullptr);
// The same, reading the drive first: for one-off runs (tests, a single
// simulation). A loop over variants or samples loads CaseData once instead.
VariantResult runVariant(const CaseSpec& cs, const CsvTable* reference,
                         const std::string& variant, const std::vector<std::string>& sets = {},
                         const std::vector<CsvTable>* corridors = nullptr);


// One case and the variants to run (empty: all of listVariants()).
struct CaseRequest {
    CaseSpec spec;
    std::vector<std::string> variants;
};

// Loads each case's reference and runs every (case, variant) pair on `jobs`
// threads, each simulation with its own Simbody system. Results come back
// in request order whatever the thread count, so they are identical at any
// `jobs`. `progress(done, total, case, variant)` is called after each pair,
// serialised.
using ProgressFn = std::function<void(int done, int total, const CaseSpec&, const VariantResult&)>;
std::vector<CaseResult> runCases(const std::vector<CaseRequest>& requests, int jobs,
                                 const ProgressFn& progress = {});

// --set PARAM=VALUE [UNIT] overrides applied to a model (SI when no unit).
ModelSpec applySets(ModelSpec m, const std::vector<std::string>& sets);

// Requirement checks on a simulated series (also used by tests).
// How the case's channels are scored (score/compare.h): its [scoring] CFC
// filter on the output grid. Every path that scores a case's channel uses it.
CompareSettings compareSettingsOf(const CaseSpec& cs);

// Channel `name` of a simulated series scored against reference samples
// (ref_t, ref_y; SI) on the series' own samples inside [t0, t1], the
// reference interpolated linearly onto them: the one path by which the run,
// the diagnosis' before/after scores and its held-out runs score.
ChannelComparison scoreSeriesChannel(const CaseSpec& cs, const Series& s, const std::string& name,
                                     const std::vector<double>& ref_t, const std::vector<double>& ref_y, double t0,
                                     double t1);

RequirementResult checkRequirement(const RequirementSpec& r, const CaseSpec& cs, const Series& s);

}  // namespace neckval
