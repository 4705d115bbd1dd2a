// Closed forms of a chain of n equal first-order lags (an Erlang delay of
// mean latency tau: the stretch reflex's and the vestibular drive's, see
// model/muscle_hill.h), from rest, and the first-order activation that
// follows an excitation rising from a bracing level; written here from
// their definitions, not taken from the code under test.
//   P(n, x) = 1 - exp(-x) sum_{k<n} x^k / k!  (regularized lower gamma)
//   unit step input:  y_n(t) = P(n, t / theta),  theta = tau / n
//   ramp input t:     y_n(t) = t P(n, t/theta) - n theta P(n + 1, t/theta)
#pragma once
#include <cmath>
#include <functional>

namespace neckval::testing {

inline double gammaP(int n, double x) {
    double term = 1, sum = 1;
    for (int k = 1; k < n; ++k) sum += (term *= x / k);
    return 1 - std::exp(-x) * sum;
}
inline double chainStep(int n, double tau, double t) { return t <= 0 ? 0 : gammaP(n, t * n / tau); }
inline double chainRamp(int n, double tau, double t) {
    const double th = tau / n;
    return t <= 0 ? 0 : t * gammaP(n, t / th) - n * th * gammaP(n + 1, t / th);
}

// The activation a(t) = b + int_0^t exp(-(t - s)/tau_act) x(s) ds / tau_act
// for an excitation b + x(s) with x rising from 0 (so the activation
// branch throughout), by composite Simpson on 4000 intervals.
inline double activationAbove(double b, double tau_act, const std::function<double(double)>& x, double t) {
    const int N = 4000;
    const double h = t / N;
    double sum = 0;
    for (int k = 0; k <= N; ++k) {
        const double s = k * h;
        sum += std::exp(-(t - s) / tau_act) * x(s) / tau_act * (k == 0 || k == N ? 1 : (k % 2 ? 4 : 2));
    }
    return b + sum * h / 3;
}

}  // namespace neckval::testing
