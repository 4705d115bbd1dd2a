#include "diagnose/confidence.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/parallel.h"

namespace neckval {
namespace {

// One candidate refitted on fold f's training blocks, scored on its held-out blocks.
struct FoldScore {
    double m2logL = 0;
    int evaluations = 0;
    long integrator_evaluations = 0;
};

FoldScore scoreFold(const CaseSpec& cs, const FitTarget& target, const BaseDrive& drive, const TrialSpec& trial,
                    const std::vector<double>& x0, const std::vector<double>& n_eff, int fold, int blocks, bool quick) {
    const size_t N = target.t.size(), nc = target.channels.size();
    std::vector<char> held(N);
    FitTarget tr = target;
    tr.sample_weight.assign(N, 0.0);
    size_t nHo = 0;
    // Blocks of equal sample counts: on the grid equal times, on a sparse
    // reference's own points equal numbers of points (each fold weighs alike).
    for (size_t k = 0; k < N; ++k) {
        const int b = std::min(blocks - 1, static_cast<int>(static_cast<double>(k) * blocks / static_cast<double>(N)));
        held[k] = b % 2 == fold;
        tr.sample_weight[k] = held[k] ? 0.0 : 1.0;
        nHo += held[k];
    }
    FitProblem p(cs, tr, drive, trial);
    FitOptions fo;
    fo.polish_evals = (quick ? 15 : 25) + 3 * static_cast<int>(trial.size());
    fo.initial_step = 0.03;  // near the full-data fit: a short local polish
    fo.starts = {p.toUnit(x0)};
    const FitResult r = fit(p, fo);
    const Evaluation& e = r.best;
    FoldScore out;
    out.evaluations = r.evaluations;
    out.integrator_evaluations = r.integrator_evaluations;
    if (!e.ok) {
        out.m2logL = 1e12;
        return out;
    }
    const double nTr = static_cast<double>(N - nHo), nH = static_cast<double>(nHo);
    for (size_t c = 0; c < nc; ++c) {
        double rssTr = 0, rssHo = 0;
        for (size_t k = 0; k < N; ++k) {
            const double d = (e.sim[c][k] - target.ref[c][k]) / target.scale[c];
            (held[k] ? rssHo : rssTr) += d * d;
        }
        const double s2 = std::max(1e-300, rssTr / nTr);
        out.m2logL += n_eff[c] * nH / static_cast<double>(N) * (std::log(s2) + rssHo / (nH * s2));
    }
    return out;
}

}  // namespace

HeldOutCheck checkHeldOut(const CaseSpec& cs, const FitTarget& target, const BaseDrive& drive, const ModelSpec& nominal,
                          const std::vector<FreeParamSpec>& free, const std::vector<const ModelCandidate*>& candidates,
                          const std::vector<double>& n_eff, bool quick, int jobs) {
    HeldOutCheck h;
    std::vector<TrialSpec> trials;
    std::vector<const ModelCandidate*> cands;
    for (const auto* c : candidates) {
        if (!c->fit.best.ok) continue;
        const bool rec = c->id == "recalibrate";
        trials.push_back({rec ? "" : c->id, free, rec ? std::vector<EffectParam>{} : findEffectParams(c->id, cs, nominal, nullptr), nominal});
        cands.push_back(c);
    }
    std::vector<FoldScore> fs(cands.size() * static_cast<size_t>(h.folds));
    parallelFor(fs.size(), jobs, [&](size_t i) {
        const size_t c = i / static_cast<size_t>(h.folds);
        fs[i] = scoreFold(cs, target, drive, trials[c], cands[c]->fit.x, n_eff, static_cast<int>(i % static_cast<size_t>(h.folds)), h.blocks, quick);
    });
    double minM = 1e300;
    for (size_t c = 0; c < cands.size(); ++c) {
        HeldOutScore s;
        s.id = cands[c]->id;
        for (int f = 0; f < h.folds; ++f) {
            s.m2logL += fs[c * static_cast<size_t>(h.folds) + static_cast<size_t>(f)].m2logL;
            s.evaluations += fs[c * static_cast<size_t>(h.folds) + static_cast<size_t>(f)].evaluations;
            s.integrator_evaluations += fs[c * static_cast<size_t>(h.folds) + static_cast<size_t>(f)].integrator_evaluations;
        }
        h.evaluations += s.evaluations;
        h.integrator_evaluations += s.integrator_evaluations;
        minM = std::min(minM, s.m2logL);
        h.scores.push_back(s);
    }
    double sum = 0;
    for (auto& s : h.scores) sum += (s.weight = std::exp(-(s.m2logL - minM) / 2));
    double bestW = -1;
    for (auto& s : h.scores) {
        s.weight /= sum;
        if (s.weight > bestW) {
            bestW = s.weight;
            h.best = s.id;
        }
    }
    return h;
}

void applyHeldOutCheck(DiagnosisResult& R, const CaseSpec& cs, const BaseDrive& drive, const ModelSpec& nominal,
                       const std::vector<FreeParamSpec>& free, const ModelCandidate& rec,
                       const std::vector<const ModelCandidate*>& ranked, const DiagnoseOptions& o) {
    if (!o.held_out || ranked.empty() || R.verdict != ranked[0]->id) return;
    std::vector<const ModelCandidate*> cands = {&rec};
    for (size_t i = 0; i < std::min<size_t>(3, ranked.size()); ++i) cands.push_back(ranked[i]);
    R.held_out = checkHeldOut(cs, R.target, drive, nominal, free, cands, R.n_eff, o.quick, o.jobs);
    R.held_out.verdict_before = R.verdict;
    R.held_out.confidence_before = R.confidence;
    R.evaluations += R.held_out.evaluations;
    R.integrator_evaluations += R.held_out.integrator_evaluations;
    double w = 0, wBest = 0;
    for (const auto& s : R.held_out.scores) {
        if (s.id == R.verdict) w = s.weight;
        wBest = std::max(wBest, s.weight);
    }
    R.confidence = std::min(R.confidence, w);
    if (R.held_out.best == R.verdict) return;
    const std::string buf = fmt::format(". Held out (2-fold, blocked in time): {} predicts best (weight {:.2f}; {} {:.2f})",
                                        R.held_out.best, wBest, R.verdict, w);
    if (R.held_out.best == "recalibrate" && w < 0.5) {
        R.verdict_text = "recalibrate: the best effect, " + R.verdict + ", does not predict held-out data better than the recalibration" + buf;
        R.verdict = "recalibrate";
        R.best_id = "recalibrate";
        R.ambiguous_with.clear();
        for (const auto& s : R.held_out.scores)
            if (s.id == "recalibrate") R.confidence = s.weight;
        return;
    }
    R.verdict_text += buf;
    if (std::find(R.ambiguous_with.begin(), R.ambiguous_with.end(), R.held_out.best) == R.ambiguous_with.end() &&
        R.held_out.best != "recalibrate")
        R.ambiguous_with.push_back(R.held_out.best);
}

}  // namespace neckval
