#include "pipeline/injury_outputs.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/units.h"
#include "signal/cfc.h"

namespace neckval {

int prescribedCfc(const std::string& role) {
    // 49 CFR 572.36(i)(1)-(3) (Hybrid III, the classes of SAE J211 Mar95):
    // head acceleration Class 1000, neck forces Class 1000, neck moments
    // Class 600 (FMVSS 208 S6.7 refers to them); 49 CFR 571.208 S6.6(a)(1):
    // Fx, Fz, My for Nij at CFC 600. Texts read: injury_outputs.h.
    if (role == "head_accel" || role == "force") return 1000;
    if (role == "moment" || role == "nij") return 600;
    throw std::invalid_argument("prescribedCfc: unknown role '" + role + "'");
}

std::vector<double> filterIfAllowed(const std::vector<double>& y, double dt, int cfc, InjuryFilter& f) {
    f.prescribed = cfc;
    const double nyquist = 0.5 / dt, design = cfc * cfcDesignConstant(CfcVariant::SaeJ211);
    if (!(design < nyquist) || y.size() < 3) {
        f.applied = false;
        f.note = fmt::format("prescribed CFC {}, not applied: output at {:.3g} kHz (Nyquist {:.4g} Hz < design {:.4g} Hz)",
                             cfc, 1e-3 / dt, nyquist, design);
        return y;
    }
    f.applied = true;
    f.note = fmt::format("CFC {} applied ({})", cfc, toString(CfcVariant::SaeJ211));
    if (1.0 / dt < 10.0 * cfc)
        f.note += fmt::format("; output at {:.3g} kHz, below J211's recommended 10 x CFC", 1e-3 / dt);
    return filterCfc(y, dt, cfc, CfcVariant::SaeJ211);
}

namespace {

double sampleStep(const Series& s) {
    if (s.t.size() < 2) throw std::invalid_argument("injury outputs: fewer than 2 samples");
    const double dt = s.t[1] - s.t[0];
    for (size_t i = 2; i < s.t.size(); ++i)
        if (std::abs((s.t[i] - s.t[i - 1]) - dt) > 1e-6 * dt)
            throw std::invalid_argument("injury outputs: the output grid is not uniform");
    return dt;
}

// The channel filtered at the role's class (recorded in out.filters).
std::vector<double> filtered(const Series& s, double dt, const std::string& channel, const std::string& role,
                             InjuryOutputs& out) {
    InjuryFilter f;
    f.role = role;
    f.channel = channel;
    std::vector<double> y = filterIfAllowed(s.get(channel).values, dt, prescribedCfc(role), f);
    out.filters.push_back(f);
    return y;
}

int appliedCfc(const InjuryOutputs& out, const std::string& channel, const std::string& role) {
    for (const auto& f : out.filters)
        if (f.channel == channel && f.role == role) return f.applied ? f.prescribed : 0;
    return 0;
}

}  // namespace

InjuryOutputs computeInjuryOutputs(const InjurySpec& spec, const Series& s) {
    InjuryOutputs out;
    if (!spec.present) return out;
    out.present = true;
    out.note = spec.note;
    const double dt = sampleStep(s);
    // HIC: the resultant of the filtered components (or the filtered
    // resultant), in g (HIC's unit convention).
    if (!spec.head_accel.empty()) {
        std::vector<double> res(s.t.size(), 0.0);
        if (spec.head_accel.size() == 1) {
            res = filtered(s, dt, spec.head_accel[0], "head_accel", out);
            for (double& a : res) a = std::abs(a);
        } else {
            for (const auto& name : spec.head_accel) {
                const std::vector<double> c = filtered(s, dt, name, "head_accel", out);
                for (size_t i = 0; i < res.size(); ++i) res[i] += c[i] * c[i];
            }
            for (double& a : res) a = std::sqrt(a);
        }
        const double g0 = parseUnit("g").to_si;  // 9.80665 m/s^2, standard gravity
        for (double& a : res) a /= g0;
        out.has_hic = true;
        out.hic15 = calcHic(s.t, res, 0.015);
        out.hic36 = calcHic(s.t, res, 0.036);
        const auto it = std::max_element(res.begin(), res.end());
        out.head_accel_peak_g = *it;
        out.head_accel_peak_time = s.t[static_cast<size_t>(it - res.begin())];
    }
    // Peaks: forces at CFC 1000, moments at CFC 600.
    std::vector<double> fx, fy, fz, mx, my;
    if (!spec.force_x.empty()) fx = filtered(s, dt, spec.force_x, "force", out);
    if (!spec.force_y.empty()) fy = filtered(s, dt, spec.force_y, "force", out);
    if (!spec.force_z.empty()) fz = filtered(s, dt, spec.force_z, "force", out);
    if (!spec.moment_x.empty()) mx = filtered(s, dt, spec.moment_x, "moment", out);
    if (!spec.moment_y.empty()) my = filtered(s, dt, spec.moment_y, "moment", out);
    const NeckPeaks np = calcNeckPeaks(s.t, NeckLoadSeries{fx, fy, fz, mx, my, spec.condyle_offset});
    auto add = [&](const char* name, const char* unit, const NeckPeak& p, const std::string& channel, int cfc) {
        if (p.present) out.neck.push_back({name, unit, p.value, p.time, channel, cfc, p.at_end});
    };
    const int cfz = appliedCfc(out, spec.force_z, "force");
    add("tension", "N", np.tension, spec.force_z, cfz);
    add("compression", "N", np.compression, spec.force_z, cfz);
    const std::string shear_from = !fx.empty() && !fy.empty() ? spec.force_x + " + " + spec.force_y
                                                              : (!fx.empty() ? spec.force_x : spec.force_y);
    add("shear", "N", np.shear, shear_from,
        !fx.empty() ? appliedCfc(out, spec.force_x, "force") : appliedCfc(out, spec.force_y, "force"));
    const int cmy = appliedCfc(out, spec.moment_y, "moment");
    add("flexion", "N m", np.flexion, spec.moment_y, cmy);
    add("extension", "N m", np.extension, spec.moment_y, cmy);
    const int cmx = appliedCfc(out, spec.moment_x, "moment");
    add("lateral_head_bent_left", "N m", np.lateral_bent_left, spec.moment_x, cmx);
    add("lateral_head_bent_right", "N m", np.lateral_bent_right, spec.moment_x, cmx);
    if (!spec.nij.empty()) {
        // Nij from Fx, Fz, My each at CFC 600 (FMVSS 208 S6.6(a)(1)).
        auto nijChannel = [&](const std::string& name) { return filtered(s, dt, name, "nij", out); };
        const std::vector<double> nfx = nijChannel(spec.force_x), nfz = nijChannel(spec.force_z),
                                  nmy = nijChannel(spec.moment_y);
        out.intercepts = NijIntercepts{};  // Hybrid III 50th male, in position
        out.intercepts.condyle_offset_m = spec.condyle_offset;
        const NijIntercepts& ic = out.intercepts;  // the label from the values calcNij uses
        out.intercept_set = fmt::format(
            "hybrid3-50m-inposition: FMVSS 208 S6.6 Hybrid III 50th male in-position intercepts, tension {:g} N, "
            "compression {:g} N, flexion {:g} N m, extension {:g} N m",
            ic.tension_N, ic.compression_N, ic.flexion_Nm, ic.extension_Nm);
        out.nij_label = spec.nij_label;
        const NijResult n = calcNij(s.t, nfx, nfz, nmy, out.intercepts);
        out.has_nij = true;
        out.nij_max = n.nij_max, out.nij_time = n.time, out.nij_mode = n.mode;
        out.nte = n.nte, out.ntf = n.ntf, out.nce = n.nce, out.ncf = n.ncf;
    }
    return out;
}

}  // namespace neckval
