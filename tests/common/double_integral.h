// The exact double integral from rest of a table linear between samples (a
// piecewise cubic): the closed form the prescribed-base tests compare the
// drive's motion with (tests/model/test_base_motion,
// tests/diagnosis/test_effects_living).
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

namespace neckval::testing {

inline double calcDoubleIntegral(const std::vector<double>& t, const std::vector<double>& a, double at) {
    double v = 0, x = 0;
    for (size_t i = 0; i + 1 < t.size() && t[i] < at; ++i) {
        const double h = std::min(at, t[i + 1]) - t[i];
        const double slope = (a[i + 1] - a[i]) / (t[i + 1] - t[i]);
        x += v * h + a[i] * h * h / 2 + slope * h * h * h / 6;
        v += a[i] * h + slope * h * h / 2;
    }
    return x;
}

}  // namespace neckval::testing
