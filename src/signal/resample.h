// Putting signals on one uniform time grid, and cropping to an interval.
// Interpolation is piecewise linear between neighbouring samples (no
// smoothing, no extrapolation): a query outside the data range throws, since
// inventing data at the ends would change the scores silently.
#pragma once

#include <cstddef>
#include <vector>

namespace neckval {

// t0, t0+dt, t0+2dt, ... up to t1. t1 itself is included when it lies within
// dt*1e-9 of a grid point (so 0..0.1 step 0.001 gives 101 points despite
// rounding). Throws std::invalid_argument for dt <= 0, t1 < t0 or non-finite.
std::vector<double> makeUniformGrid(double t0, double t1, double dt);

// Linear interpolation of (t, y) at each tq (any order). t must be strictly
// increasing and finite (checkTimeAxis). Queries may lie outside
// [t.front(), t.back()] by at most 1e-12 s (then they take the end value);
// farther out throws std::invalid_argument naming the query.
std::vector<double> interpLinear(const std::vector<double>& t, const std::vector<double>& y,
                                 const std::vector<double>& tq);

// The same at one time tq, held at the end values outside [t.front(),
// t.back()], without checks (t strictly increasing, non-empty): the one
// linear interpolation the project uses (time functions, the fit's shifted
// channels, requirement values).
double interpLinearAt(const std::vector<double>& t, const std::vector<double>& y, double tq);

// (t, y) as the piecewise-linear function through its samples, with its
// exact running integral (HIC's windows, a pulse's mean). Holds references:
// t and y must outlive it; t strictly increasing, at least two samples.
class LinearSignal {
public:
    LinearSignal(const std::vector<double>& t, const std::vector<double>& y);
    double valueAt(double tau) const;
    double integralTo(double tau) const;  // from t.front(); linear beyond the ends
    double integralAtSample(std::size_t i) const { return cumulative_[i]; }

private:
    std::size_t segment(double tau) const;
    double slope(std::size_t k) const { return (y_[k + 1] - y_[k]) / (t_[k + 1] - t_[k]); }
    const std::vector<double>& t_;
    const std::vector<double>& y_;
    std::vector<double> cumulative_;
};

struct SampledSeries {
    std::vector<double> t, y;
};

// The samples with t_start <= t <= t_end (1e-12 s slack at both ends).
// No interpolation: use resampleUniform to get exact interval ends.
// Throws if the interval is empty or inverted.
SampledSeries cropToInterval(const std::vector<double>& t, const std::vector<double>& y,
                             double t_start, double t_end);

// interpLinear onto makeUniformGrid(t_start, t_end, dt).
SampledSeries resampleUniform(const std::vector<double>& t, const std::vector<double>& y,
                              double t_start, double t_end, double dt);

}  // namespace neckval
