// Diagnosis: what the simulation gets wrong, the likely cause, the model
// extension that fixes it, and the gain.
//
// Procedure (one case variant against one reference):
//  1. nominal: the model as given, scored;
//  2. recalibrate: the case's free parameters fitted (CMA-ES + BOBYQA);
//  3a. effects a recalibration reproduces on the compared channels set
//     aside (checkMimicry: the data cannot tell them apart);
//  3. each other applicable effect of the catalog fitted jointly with the free
//     parameters (BOBYQA from several starts, seeded by step 2);
//  4. models compared by AICc and BIC on the Gaussian profile likelihood,
//     -2 log L = sum_c N_eff,c log(RSS_c / N_c), with the effective sample
//     size N_eff,c = N_c (1 - rho_c) / (1 + rho_c) from the lag-1
//     autocorrelation rho_c of the best model's residuals (AR(1)), so
//     correlated residuals do not count as independent evidence;
//  5. verdict: an effect when its BIC beats recalibration by more than the
//     threshold (default 10, "very strong" on the Kass-Raftery scale, or
//     the (1 - alpha) quantile of a parametric bootstrap of the recalibrated
//     model with the case's noise model); "ambiguous between X and Y" when
//     the runner-up is within 2 of the best (an effect verdict is then
//     refitted on held-out time blocks, confidence.h: its confidence is at
//     most its held-out weight, and it yields to the recalibration when
//     that predicts better); else "recalibrate" if
//     recalibration beats the nominal model by the threshold; else "none"
//     when the nominal residuals look like noise (Ljung-Box white in most
//     channels), or "unexplained" when they are structured but nothing in
//     the catalog earns its parameters. An effect is named only if it
//     also adds at least [diagnosis] min_change (default 2 %) of the
//     channels' RMS to the recalibrated curves: smaller gains may be
//     fitting an offset or drift the Gaussian likelihood does not model;
//  6. evidence: residuals per channel and phase (RMS, Ljung-Box whiteness,
//     cross-correlation with the input), sliding-window re-estimation of
//     the free parameters with a constancy test and a breakpoint estimate.
// Each step is a named helper in diagnose.cpp (fitNominal,
// fitRecalibration, findEffectsToFit, fitEffects, fitPairs, compareModels,
// findThreshold, decideVerdict, testResiduals, checkUnexplained,
// estimateWindows, scoreBeforeAfter) on one DiagnosisContext; a new check
// is one more helper called from diagnose().
// Limits: pairs only of the best effect with the next two (3b); the
// likelihood is Gaussian; the bootstrap, when asked for, costs B times the fits.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "diagnose/fit.h"
#include "model/series.h"
#include "model/spec.h"

namespace neckval {

struct DiagnoseOptions {
    int jobs = 2;
    std::vector<std::string> effects;  // empty: every applicable effect
    double threshold = 10;             // BIC units
    int bootstrap = 0;                 // replicates for the threshold (0: fixed)
    double alpha = 0.05;
    int windows = 4;       // sliding-window re-estimation (0: skip)
    bool quick = false;    // fewer evaluations (tests)
    bool held_out = true;  // check an effect verdict on held-out time blocks (confidence.h)
    std::function<void(const std::string&)> progress;
};

struct ModelCandidate {
    std::string id;  // "nominal", "recalibrate" or an effect id
    std::string title, cause;
    FitResult fit;
    int k = 0;  // fitted parameters
    double m2logL = 0, aicc = 0, bic = 0;
    double d_bic = 0, d_aicc = 0;  // against recalibrate
    double weight = 0;             // BIC model weight among the candidates
    // RMS of (this fit's curves - the recalibrated fit's) over the compared
    // channels, each relative to its reference RMS: what the effect adds.
    double change_vs_recalibrate = 0;
};

struct WindowEstimate {
    double t0, t1;              // s
    std::vector<double> x, se;  // free parameters in this window
};

struct ResidualStats {
    std::string channel, model;
    std::vector<double> phase_rms;               // per phase, channel unit (SI)
    std::vector<double> phase_edges;             // s
    double ljung_box_q = 0, ljung_box_crit = 0;  // lag 10 on decimated residuals
    bool white = false;
    double max_xcorr_input = 0, xcorr_lag_ms = 0;
};

// Can a recalibration mimic the effect on this case's compared channels?
// The effect's noise-free response at its typical size (each parameter's
// start value; a shift or offset that starts at 0: a quarter of its upper
// bound) is the target and the free parameters are fitted to it from
// their nominal values; `unexplained` is the RMS of what remains over the
// RMS of the effect's change, weighted as the fit objective. Near 0 the
// data cannot tell the effect from a recalibration, whatever the noise:
// VDT L7's head moves only along its 1-DOF slip joint, and there an added
// head mass m is exactly a rescaling of the joint's stiffness and damping
// by m0 / (m0 + m) on its acceleration. Such an effect is not fitted; the
// diagnosis says which effects the recalibration stands for.
// Cost: 2 + a quick polish (2n + 7 simulations, n free parameters); the
// full polish (40 + 20 n more) only when that leaves less than
// `kMimicScreen` unexplained.
struct MimicCheck {
    std::string id;
    double unexplained = 1;      // RMS left / RMS of the effect's change
    double change = 0;           // RMS of the effect's change / reference RMS (objective units, square root)
    std::vector<double> free_x;  // the recalibration that mimics it (free parameters' own units)
    int evaluations = 0;         // simulations
    bool mimicked = false;       // unexplained < kMimicThreshold
};
constexpr double kMimicScreen = 0.3;      // above this after the quick polish: distinct, stop
constexpr double kMimicThreshold = 0.02;  // below this: indistinguishable (2 % of the effect's change)

// An effect verdict scored where its fit could not see (confidence.h).
struct HeldOutScore {
    std::string id;
    double m2logL = 0;  // held-out -2 log L summed over the folds
    double weight = 0;  // predictive weight among the checked candidates
    int evaluations = 0;
};
struct HeldOutCheck {
    int folds = 2, blocks = 8;
    std::vector<HeldOutScore> scores;  // recalibrate first, then effects by BIC
    std::string best;                  // the largest held-out weight ("" when not run)
    int evaluations = 0;
    std::string verdict_before;  // the verdict and confidence on BIC alone
    double confidence_before = 0;
};

struct DiagnosisResult {
    std::string case_id, variant, reference_label;
    FitTarget target;
    std::vector<ModelCandidate> candidates;  // nominal, recalibrate, effects (fit order)
    std::vector<std::string> skipped;        // "effect: why not applicable"
    std::vector<MimicCheck> mimicked;        // effects a recalibration reproduces here (not fitted)
    std::vector<double> n_eff;               // per channel
    double se_inflation = 1;                 // standard errors scaled by sqrt(N / N_eff) (>= 1)
    double threshold = 10;
    double min_change = 0.02;  // the case's floor on what a named effect adds (DiagnosisSpec::min_change)
    std::string below_floor;   // the best effect by BIC when it passed the threshold but not the floor
    std::string threshold_source;
    std::string verdict, verdict_text;  // "none" | "recalibrate" | effect id | "ambiguous"
    std::vector<std::string> ambiguous_with;
    double confidence = 0;  // BIC weight of the verdict's model (capped by its held-out weight)
    HeldOutCheck held_out;
    std::vector<ResidualStats> residuals;
    std::vector<WindowEstimate> windows;
    double constancy_chi2 = 0, constancy_crit = 0;
    bool constant = true;
    double breakpoint_ms = NAN;         // the verdict effect's onset where it has one, else window_breakpoint_ms
    double window_breakpoint_ms = NAN;  // the first window departing from the first by > 2 combined SE
    // Scores on the case's own settings (ISO/TS 18571 total per channel).
    std::vector<std::pair<std::string, double>> score_before, score_after;
    Series series_nominal, series_best;
    std::string best_id;
    double wall_seconds = 0;
    int evaluations = 0;              // simulations, all stages
    long integrator_evaluations = 0;  // derivative evaluations over them
    double simulated_seconds = 0;
};

// Step 5 of diagnose(), exposed for its unit test: sets R.verdict,
// verdict_text, confidence, best_id, ambiguous_with and below_floor from the
// scored candidates (d_bic, d_aicc, weight, change_vs_recalibrate set) and
// R.threshold, R.min_change; returns the effects that may be named, by BIC.
std::vector<const ModelCandidate*> decideVerdict(const ModelCandidate& nom, const ModelCandidate& rec,
                                                 const std::vector<ModelCandidate>& eff, DiagnosisResult& R);

MimicCheck checkMimicry(const CaseSpec& cs, const FitTarget& target, const BaseDrive& drive, const ModelSpec& nominal,
                        const std::string& id, const std::vector<EffectParam>& params);

// Step 2 alone: the case's free parameters fitted to the target (CMA-ES
// from the nominal values, then BOBYQA).
FitResult calibrate(const CaseSpec& cs, const FitTarget& target, const BaseDrive& drive, const ModelSpec& nominal,
                    bool quick);

DiagnosisResult diagnose(const CaseSpec& cs, const std::string& variant, const std::vector<double>& ref_t,
                         const std::vector<std::pair<std::string, std::vector<double>>>& ref_channels,
                         const std::string& reference_label, const DiagnoseOptions& o);

nlohmann::json toJson(const DiagnosisResult& r, const CaseSpec& cs);

}  // namespace neckval
