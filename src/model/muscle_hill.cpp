#include "model/muscle_hill.h"

#include <algorithm>
#include <cmath>

namespace neckval {

double calcHillForceLength(const HillParams& p, double l) { return std::exp(-(l - 1) * (l - 1) / p.gamma); }

double calcHillForceVelocity(const HillParams& p, double v) {
    if (v <= -1) return 0;  // faster than v_max shortening: no force
    if (v <= 0) return (1 + v) / (1 - v / p.Af);
    const double c = 2 + 2 / p.Af;
    return (p.Flen - 1 + c * p.Flen * v) / (p.Flen - 1 + c * v);
}

double calcHillActiveForce(const HillParams& p, double area, double a, double L, double Ldot, double L_opt) {
    const double v = Ldot / ((0.25 + 0.75 * a) * p.v_max * L_opt);
    return a * calcHillForceLength(p, L / L_opt) * calcHillForceVelocity(p, v) * p.sigma_max * area;
}

double calcExcitation(const ExcitationParams& e, double t) {
    return std::clamp(t < e.onset + e.delay ? e.bracing : e.reflex, 0.0, 1.0);
}

void calcDelayChainRates(const StretchReflexParams& r, double x, const double* y, double* ydot) {
    const double rate = r.stages / r.delay;  // 1 / (tau_s / n)
    for (int k = 0; k < r.stages; ++k) ydot[k] = ((k == 0 ? x : y[k - 1]) - y[k]) * rate;
}

double calcReflexExcitation(const StretchReflexParams& r, double u, double delayed_stretch) {
    return std::clamp(u + r.gain * std::max(0.0, delayed_stretch - r.threshold), 0.0, 1.0);
}

void calcVestibularRates(const VestibularParams& p, const double* v, const double* y, double* ydot) {
    const double rate = p.stages / p.delay;  // 1 / theta
    for (int k = 0; k < 3; ++k) ydot[k] = (v[k] - y[k]) * rate;
    double a = 0;  // |v - w| / theta: the acceleration through the first lag, m/s^2
    for (int k = 0; k < 3; ++k) a += (v[k] - y[k]) * (v[k] - y[k]);
    double x = std::sqrt(a) * rate;
    for (int k = 3; k < countVestibularStates(p); ++k) {
        ydot[k] = (x - y[k]) * rate;
        x = y[k];
    }
}

double calcVestibularSignal(const VestibularParams& p, const double* v, const double* y) {
    if (p.stages > 1) return y[countVestibularStates(p) - 1];
    double a = 0;
    for (int k = 0; k < 3; ++k) a += (v[k] - y[k]) * (v[k] - y[k]);
    return std::sqrt(a) * p.stages / p.delay;
}

double calcVestibularExcitation(const VestibularParams& p, double signal) {
    return p.gain * std::max(0.0, signal - p.threshold);
}

double calcActivationRate(const HillParams& p, double u, double a) {
    return (u - a) / (u > a ? p.tau_act : p.tau_deact);
}

}  // namespace neckval
