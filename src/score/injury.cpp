#include "score/injury.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "signal/resample.h"
#include "signal/series_check.h"

namespace neckval {

namespace {

double hicOfWindow(double integral, double width) {
    if (!(integral > 0) || !(width > 0)) return 0.0;
    return integral * integral * std::sqrt(integral) / (width * std::sqrt(width));
}

}  // namespace

HicResult calcHic(const std::vector<double>& t, const std::vector<double>& a_res_g,
                  double max_window_s) {
    checkSeries(t, a_res_g, "calcHic");
    if (t.size() < 2) throw std::invalid_argument("calcHic: need at least 2 samples");
    if (!(max_window_s > 0)) throw std::invalid_argument("calcHic: max_window_s must be > 0");
    const LinearSignal signal(t, a_res_g);
    const std::size_t n = t.size();
    const double slack = 1e-12;  // s; so a window of exactly max_window_s on the grid counts
    HicResult best{};
    best.window_max = max_window_s;
    auto consider = [&](double t1, double t2, double integral) {
        const double hic = hicOfWindow(integral, t2 - t1);
        if (hic > best.hic) {
            best.hic = hic;
            best.t1 = t1;
            best.t2 = t2;
            best.mean_accel_g = integral / (t2 - t1);
        }
    };
    // (1) Windows whose ends are samples.
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n && t[j] - t[i] <= max_window_s + slack; ++j)
            consider(t[i], t[j], signal.integralAtSample(j) - signal.integralAtSample(i));
    // (2) Windows of width exactly max_window_s. Between breakpoints (t1 or
    // t1 + W on a sample) the integral is quadratic in t1, with its stationary
    // point where a(t1 + W) = a(t1).
    const double w = max_window_s;
    if (t.back() - t.front() > w) {
        std::vector<double> breaks;
        for (std::size_t i = 0; i < n; ++i) {
            if (t[i] <= t.back() - w) breaks.push_back(t[i]);
            if (t[i] - w >= t.front()) breaks.push_back(t[i] - w);
        }
        std::sort(breaks.begin(), breaks.end());
        auto windowIntegral = [&](double t1) { return signal.integralTo(t1 + w) - signal.integralTo(t1); };
        for (std::size_t b = 0; b < breaks.size(); ++b) {
            const double p = breaks[b];
            consider(p, p + w, windowIntegral(p));
            if (b + 1 == breaks.size() || breaks[b + 1] - p <= 0) continue;
            const double q = breaks[b + 1];
            // a is continuous and linear on [p, q] at both t1 and t1 + W.
            const double gp = signal.valueAt(p + w) - signal.valueAt(p);
            const double gq = signal.valueAt(q + w) - signal.valueAt(q);
            if ((gp > 0 && gq < 0) || (gp < 0 && gq > 0)) {
                const double root = p + gp * (q - p) / (gp - gq);
                consider(root, root + w, windowIntegral(root));
            }
        }
    }
    return best;
}

NijResult calcNij(const std::vector<double>& t, const std::vector<double>& Fx_N,
                  const std::vector<double>& Fz_N, const std::vector<double>& My_Nm,
                  const NijIntercepts& c) {
    checkSeries(t, Fx_N, "calcNij Fx");
    checkSeries(t, Fz_N, "calcNij Fz");
    checkSeries(t, My_Nm, "calcNij My");
    if (!(c.tension_N > 0 && c.compression_N > 0 && c.flexion_Nm > 0 && c.extension_Nm > 0))
        throw std::invalid_argument("calcNij: intercepts must be > 0");
    NijResult res{};
    res.nij.resize(t.size());
    res.moc_Nm.resize(t.size());
    res.nij_max = -1;
    for (std::size_t i = 0; i < t.size(); ++i) {
        const double moc = My_Nm[i] - c.condyle_offset_m * Fx_N[i];
        const bool tension = Fz_N[i] >= 0, flexion = moc >= 0;
        const double value = std::abs(Fz_N[i]) / (tension ? c.tension_N : c.compression_N) +
                             std::abs(moc) / (flexion ? c.flexion_Nm : c.extension_Nm);
        res.moc_Nm[i] = moc;
        res.nij[i] = value;
        double& mode_max = tension ? (flexion ? res.ntf : res.nte) : (flexion ? res.ncf : res.nce);
        mode_max = std::max(mode_max, value);
        if (value > res.nij_max) {
            res.nij_max = value;
            res.time = t[i];
            res.mode = tension ? (flexion ? "NTF" : "NTE") : (flexion ? "NCF" : "NCE");
        }
    }
    return res;
}

NeckPeaks calcNeckPeaks(const std::vector<double>& t, const NeckLoadSeries& L) {
    const std::pair<const std::vector<double>*, const char*> given[] = {
        {&L.Fx_N, "calcNeckPeaks Fx"}, {&L.Fy_N, "calcNeckPeaks Fy"}, {&L.Fz_N, "calcNeckPeaks Fz"}, {&L.Mx_Nm, "calcNeckPeaks Mx"}, {&L.My_Nm, "calcNeckPeaks My"}};
    checkTimeAxis(t, "calcNeckPeaks");
    for (const auto& [y, what] : given)
        if (!y->empty()) checkSeries(t, *y, what);
    // The maximum of sense * y (its first sample on ties), at_end when that
    // sample is the last.
    auto peak = [&t](const std::vector<double>& y, double sense) {
        NeckPeak p;
        p.present = !y.empty();
        p.time = t.front();
        for (std::size_t i = 0; i < y.size(); ++i)
            if (sense * y[i] > p.value) p.value = sense * y[i], p.time = t[i];
        p.at_end = p.value > 0 && p.time >= t.back();
        return p;
    };
    NeckPeaks p;
    p.tension = peak(L.Fz_N, +1);
    p.compression = peak(L.Fz_N, -1);
    if (!L.Fx_N.empty() || !L.Fy_N.empty()) {
        std::vector<double> shear(t.size(), 0.0);
        for (const auto* v : {&L.Fx_N, &L.Fy_N})
            if (!v->empty())
                for (std::size_t i = 0; i < shear.size(); ++i) shear[i] += (*v)[i] * (*v)[i];
        for (double& x : shear) x = std::sqrt(x);
        p.shear = peak(shear, +1);
    }
    if (!L.My_Nm.empty()) {
        // About the occipital condyles: Moc = My - d Fx.
        std::vector<double> moc = L.My_Nm;
        if (L.condyle_offset_m != 0 && !L.Fx_N.empty())
            for (std::size_t i = 0; i < moc.size(); ++i) moc[i] -= L.condyle_offset_m * L.Fx_N[i];
        p.flexion = peak(moc, +1);
        p.extension = peak(moc, -1);
    }
    p.lateral_bent_left = peak(L.Mx_Nm, +1);
    p.lateral_bent_right = peak(L.Mx_Nm, -1);
    return p;
}

NeckPeaks calcNeckPeaks(const std::vector<double>& t, const std::vector<double>& Fx_N,
                        const std::vector<double>& Fz_N, const std::vector<double>& My_Nm,
                        double condyle_offset_m) {
    checkSeries(t, Fx_N, "calcNeckPeaks Fx");
    checkSeries(t, Fz_N, "calcNeckPeaks Fz");
    checkSeries(t, My_Nm, "calcNeckPeaks My");
    return calcNeckPeaks(t, NeckLoadSeries{Fx_N, {}, Fz_N, {}, My_Nm, condyle_offset_m});
}

}  // namespace neckval
