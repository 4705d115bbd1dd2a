#include "truth/measure.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "signal/cfc.h"
#include "truth/util.h"

namespace neckval::truth {
namespace {

double rms(const std::vector<double>& y) {
    double ss = 0;
    for (double v : y) ss += v * v;
    return std::sqrt(ss / static_cast<double>(y.size()));
}

}  // namespace

nlohmann::json toJson(const NoiseModel& n) {
    return {{"name", n.name}, {"snr_db", n.snr_db}, {"ar1_correlation_ms", n.corr_ms}, {"cfc", n.cfc}, {"offset_of_rms", n.offset}, {"drift_of_rms", n.drift}, {"jitter_us", n.jitter_us}, {"digitised_points", n.points}};
}

NoiseModel drawNoise(const std::string& name, std::mt19937_64& g) {
    NoiseModel n;
    n.name = name;
    if (name == "white") return n;
    if (name == "lab") {
        n.snr_db = uni(g, 25, 35);
        n.corr_ms = logUni(g, 0.3, 5);
        n.cfc = std::vector<int>{60, 180, 600}[std::uniform_int_distribution<int>(0, 2)(g)];
        n.offset = uni(g, 0, 0.02);
        n.drift = uni(g, 0, 0.02);
        n.jitter_us = uni(g, 0, 50);
        return n;
    }
    if (name == "digitised") {
        n.snr_db = uni(g, 30, 40);
        n.cfc = 180;
        n.offset = uni(g, 0, 0.01);
        n.points = std::uniform_int_distribution<int>(60, 150)(g);
        return n;
    }
    throw std::invalid_argument("unknown noise model '" + name + "' (white, lab, digitised)");
}

Reference measure(const std::vector<double>& t, const std::vector<std::pair<std::string, std::vector<double>>>& clean,
                  const NoiseModel& n, std::mt19937_64& g) {
    if (t.size() < 3) throw std::invalid_argument("measure: fewer than 3 samples");
    const double dt = t[1] - t[0], T = t.back() - t.front();
    std::normal_distribution<double> N01(0, 1);
    // One clock for all channels.
    std::vector<double> tj(t);
    if (n.jitter_us > 0)
        for (double& x : tj) x += n.jitter_us * 1e-6 * N01(g);
    Reference out;
    out.t = t;
    for (const auto& [name, y0] : clean) {
        const double r = rms(y0), sigma = n.snr_db > 0 ? r * std::pow(10.0, -n.snr_db / 20) : 0;
        const double off = (uni(g, 0, 1) < 0.5 ? -1 : 1) * n.offset * r;
        const double dr = (uni(g, 0, 1) < 0.5 ? -1 : 1) * n.drift * r;
        const double phi = n.corr_ms > 0 ? std::exp(-dt / (n.corr_ms * 1e-3)) : 0;
        double x = sigma * N01(g);  // stationary start
        std::vector<double> y(t.size());
        for (size_t k = 0; k < t.size(); ++k) {
            if (k > 0) x = phi * x + sigma * std::sqrt(1 - phi * phi) * N01(g);
            y[k] = interpHeld(t, y0, tj[k]) + off + dr * (t[k] - t.front()) / T + (n.points > 0 ? 0 : x);
        }
        if (n.cfc > 0) y = filterCfc(y, dt, n.cfc);
        out.channels.push_back({name, y});
    }
    if (n.points > 0) {
        // Digitised: irregular times (both ends kept), each read with an error.
        std::vector<double> ts = {t.front(), t.back()};
        while (ts.size() < static_cast<size_t>(n.points)) ts.push_back(uni(g, t.front(), t.back()));
        std::sort(ts.begin(), ts.end());
        for (auto& [name, y] : out.channels) {
            const double sigma = n.snr_db > 0 ? rms(y) * std::pow(10.0, -n.snr_db / 20) : 0;
            std::vector<double> yd;
            for (double x : ts) yd.push_back(interpHeld(t, y, x) + sigma * N01(g));
            y = yd;
        }
        out.t = ts;
    }
    return out;
}

}  // namespace neckval::truth
