// Small helpers the truth generators and their tests share: the draws'
// uniform and log-uniform sizes, peaks and differences of traces, and
// linear interpolation held at the ends.
#pragma once
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace neckval::truth {

inline double uni(std::mt19937_64& g, double a, double b) { return a + (b - a) * std::uniform_real_distribution<double>(0, 1)(g); }
inline double logUni(std::mt19937_64& g, double a, double b) { return a * std::pow(b / a, uni(g, 0, 1)); }

inline double peakAbs(const std::vector<double>& y) {
    double p = 0;
    for (double v : y) p = std::max(p, std::abs(v));
    return p;
}
inline double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) m = std::max(m, std::abs(a[k] - b[k]));
    return m;
}

// y(x) linear between the samples (t increasing), held at the ends.
inline double interpHeld(const std::vector<double>& t, const std::vector<double>& y, double x) {
    if (x <= t.front()) return y.front();
    if (x >= t.back()) return y.back();
    const size_t i = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin());
    const double w = (x - t[i - 1]) / (t[i] - t[i - 1]);
    return y[i - 1] + w * (y[i] - y[i - 1]);
}

}  // namespace neckval::truth
