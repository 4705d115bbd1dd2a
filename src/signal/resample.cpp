#include "signal/resample.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "signal/series_check.h"

namespace neckval {

namespace {
constexpr double kTimeSlack = 1e-12;  // s; absorbs rounding in CSV times
}

std::vector<double> makeUniformGrid(double t0, double t1, double dt) {
    if (!std::isfinite(t0) || !std::isfinite(t1) || !std::isfinite(dt))
        throw std::invalid_argument("makeUniformGrid: non-finite argument");
    if (!(dt > 0)) throw std::invalid_argument("makeUniformGrid: dt must be > 0");
    if (t1 < t0) throw std::invalid_argument("makeUniformGrid: t1 before t0");
    const auto steps = static_cast<std::size_t>(std::floor((t1 - t0) / dt + 1e-9));
    std::vector<double> grid(steps + 1);
    // t0 + i*dt, not accumulated sums, so the error does not grow along the grid.
    for (std::size_t i = 0; i <= steps; ++i) grid[i] = t0 + static_cast<double>(i) * dt;
    return grid;
}

std::vector<double> interpLinear(const std::vector<double>& t, const std::vector<double>& y,
                                 const std::vector<double>& tq) {
    checkSeries(t, y, "interpLinear");
    std::vector<double> out(tq.size());
    for (std::size_t k = 0; k < tq.size(); ++k) {
        const double q = tq[k];
        if (!(q >= t.front() - kTimeSlack && q <= t.back() + kTimeSlack)) {
            std::ostringstream msg;
            msg << "interpLinear: query time " << q << " at index " << k << " outside data range ["
                << t.front() << ", " << t.back() << "]";
            throw std::invalid_argument(msg.str());
        }
        out[k] = interpLinearAt(t, y, q);
    }
    return out;
}

double interpLinearAt(const std::vector<double>& t, const std::vector<double>& y, double tq) {
    if (tq <= t.front()) return y.front();
    if (tq >= t.back()) return y.back();
    const auto hi = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), tq) - t.begin());
    const std::size_t lo = hi - 1;
    const double w = (tq - t[lo]) / (t[hi] - t[lo]);
    return y[lo] + w * (y[hi] - y[lo]);
}

SampledSeries cropToInterval(const std::vector<double>& t, const std::vector<double>& y,
                             double t_start, double t_end) {
    checkSeries(t, y, "cropToInterval");
    if (!(t_end > t_start)) throw std::invalid_argument("cropToInterval: t_end must exceed t_start");
    SampledSeries out;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] >= t_start - kTimeSlack && t[i] <= t_end + kTimeSlack) {
            out.t.push_back(t[i]);
            out.y.push_back(y[i]);
        }
    }
    if (out.t.empty()) {
        std::ostringstream msg;
        msg << "cropToInterval: no samples in [" << t_start << ", " << t_end << "]";
        throw std::invalid_argument(msg.str());
    }
    return out;
}

SampledSeries resampleUniform(const std::vector<double>& t, const std::vector<double>& y,
                              double t_start, double t_end, double dt) {
    SampledSeries out;
    out.t = makeUniformGrid(t_start, t_end, dt);
    out.y = interpLinear(t, y, out.t);
    return out;
}

LinearSignal::LinearSignal(const std::vector<double>& t, const std::vector<double>& y) : t_(t), y_(y) {
    cumulative_.assign(t.size(), 0.0);
    for (std::size_t i = 1; i < t.size(); ++i)
        cumulative_[i] = cumulative_[i - 1] + 0.5 * (t[i] - t[i - 1]) * (y[i] + y[i - 1]);
}

double LinearSignal::valueAt(double tau) const {
    const std::size_t k = segment(tau);
    return y_[k] + slope(k) * (tau - t_[k]);
}

double LinearSignal::integralTo(double tau) const {
    const std::size_t k = segment(tau);
    const double h = tau - t_[k];
    return cumulative_[k] + y_[k] * h + 0.5 * slope(k) * h * h;
}

std::size_t LinearSignal::segment(double tau) const {
    const auto it = std::upper_bound(t_.begin(), t_.end(), tau);
    const auto k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - t_.begin(), 1) - 1);
    return std::min(k, t_.size() - 2);
}

}  // namespace neckval
