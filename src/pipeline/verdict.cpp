#include "pipeline/verdict.h"

#include <fmt/format.h>

#include <algorithm>

namespace neckval {

namespace {

std::string referenceKind(const CaseResult& c, const VariantResult& v) {
    const ReferenceSpec& ref = c.spec.reference;
    if (c.has_reference && !ref.self_variant.empty() && ref.self_variant == v.variant) return "self-check";
    const std::string& k = ref.origin.kind;
    if (c.has_reference) {
        // A mean of measured runs is derived from measurements.
        if (k == "measured" || (k == "derived" && !ref.runs.empty())) return "measured";
        if (k == "model_result") return "model result";
        return k.empty() ? "reference" : k;
    }
    if (!c.spec.requirements.empty()) {
        if (k == "published") return "published";
        if (k == "model_result") return "model result";
        if (k == "stated") return "stated findings";
        return k.empty() ? "requirements" : k;
    }
    return "none";
}

}  // namespace

Verdict calcVerdict(const CaseResult& c, const VariantResult& v) {
    Verdict out;
    out.reference_kind = referenceKind(c, v);
    if (!v.ok) {
        out.status = "FAILED";
        out.why = "the simulation failed: " + v.failure;
        return out;
    }
    double sum = 0;
    out.worst_r = 2;
    for (const auto& s : v.scores) {
        ++out.scored;
        sum += s.iso.total;
        if (s.iso.total < out.worst_r) {
            out.worst_r = s.iso.total;
            out.worst_channel = s.channel;
        }
    }
    if (out.scored) out.mean_r = sum / out.scored;
    else out.worst_r = 0;
    std::vector<std::string> failedGates;
    for (const auto& q : v.requirements) {
        if (q.role == "gating") {
            ++out.gating_total;
            if (q.pass) ++out.gating_pass;
            else failedGates.push_back(q.id);
        } else if (q.role == "calibration") {
            ++out.calibration_total;
            out.calibration_met += q.pass;
        } else {
            ++out.informational_total;
            out.informational_pass += q.pass;
        }
    }
    const std::string scores =
        out.scored ? fmt::format("mean R {:.3f} over {} channel(s), worst {} {:.3f}", out.mean_r, out.scored,
                                 out.worst_channel, out.worst_r)
                   : std::string();
    if (out.reference_kind == "self-check") {
        out.status = "self-check";
        out.why = "the reference is this variant's own output (" + c.spec.reference.label +
                  "): R = 1 by construction, not validation";
        return out;
    }
    if (out.gating_total) {
        out.status = failedGates.empty() ? "pass" : "fail";
        std::string list;
        for (size_t i = 0; i < failedGates.size() && i < 3; ++i) list += (i ? ", " : "") + failedGates[i];
        if (failedGates.size() > 3) list += fmt::format(" and {} more", failedGates.size() - 3);
        out.why = failedGates.empty()
                      ? fmt::format("all {} gating check(s) pass", out.gating_total)
                      : fmt::format("{} of {} gating check(s) fail: {}", failedGates.size(), out.gating_total, list);
        if (!scores.empty()) out.why += "; " + scores;
    } else if (out.scored) {
        out.status = "scored";
        out.why = scores + "; no gating check";
    } else {
        out.status = "unscored";
        out.why = out.reference_kind == "none" ? "no reference: run and reported, not scored"
                                               : "no gating check: nothing here is an independent pass";
    }
    if (out.calibration_total)
        out.why += fmt::format("; calibration targets (met by construction, not counted): {} of {} met",
                               out.calibration_met, out.calibration_total);
    return out;
}

std::string describeVerdictStatus(const std::string& status) {
    if (status == "pass") return "gating checks pass";
    if (status == "fail") return "gating checks FAIL";
    if (status == "FAILED") return "simulation FAILED";
    if (status == "self-check") return "self-check only";
    if (status == "scored") return "scored (no gate)";
    return "not scored";
}

}  // namespace neckval
