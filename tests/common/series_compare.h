// Two simulations of the same channels compared sample by sample: each
// channel's largest difference against 2e-4 of the reference's peak (the
// cases' declared-accuracy gate: 0.02 %), printed as a table; a channel
// that is zero throughout must stay at round-off (1e-12 in SI).
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "model/series.h"

namespace neckval {

inline void expectWithinTwoHundredthsOfAPercent(const Series& s, const Series& ref, const std::string& label) {
    ASSERT_EQ(s.t.size(), ref.t.size()) << label;
    std::printf("  %-24s %14s %14s %9s\n", "channel", "max |diff|", "peak", "% of peak");
    for (const auto& rc : ref.channels) {
        const auto& v = s.get(rc.name).values;
        double diff = 0, peak = 0;
        for (size_t k = 0; k < v.size(); ++k) {
            diff = std::max(diff, std::abs(v[k] - rc.values[k]));
            peak = std::max(peak, std::abs(rc.values[k]));
        }
        std::printf("  %-24s %14.6g %14.6g %9.4f\n", rc.name.c_str(), diff, peak, peak > 0 ? 100 * diff / peak : 0.0);
        EXPECT_LE(diff, 2e-4 * peak + 1e-12) << label << " " << rc.name << " [" << rc.si_unit << "]";
    }
}

}  // namespace neckval
