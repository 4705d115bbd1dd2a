// Injury outputs of a simulated variant: HIC15/HIC36 of the head cg
// acceleration, the upper-neck peaks and Nij, from the channels a case's
// [injury] section names (model/spec.h InjurySpec). Model predictions,
// informational: no requirement reads them.
//
// Filters, as the regulations prescribe them (texts read, eCFR): head
// acceleration CFC 1000 (each component, then the resultant; a case that
// has only the resultant as a channel gets the resultant filtered),
// upper-neck forces CFC 1000, upper-neck moments CFC 600: 49 CFR 572.36(i)
// (Hybrid III: "(1) Head acceleration - Class 1000, (2) Neck forces - Class
// 1000, (3) Neck moments - Class 600", the classes SAE J211 Mar95 sets
// forth), which FMVSS 208 S6.7 applies wherever S6 names no class (the peak
// tension and compression of S6.6(b), (c)); Nij from Fx, Fz and My at CFC
// 600: 49 CFR 571.208 S6.6(a)(1) ("filtered for Nij purposes at SAE J211/1
// MAR95 Channel Frequency Class 600"). For the Hybrid II (Part 572 subpart
// B) 572.11(e)(1) gives head acceleration Class 1000 too. SAE J211-1's own
// table was not at hand; the CFR quotes its classes. A class is applied
// only where the
// output rate allows it: its design frequency CFC x 2.0775 must lie below
// the Nyquist frequency (signal/cfc.h). Where it does not (NBDL's 0.5 ms
// output: Nyquist 1000 Hz < 2078 Hz), the channel is used unfiltered and the
// result says so: "prescribed CFC 1000, not applied: output at 2 kHz".
//
// Sign convention: SAE J211 upper neck, the load the neck applies to the
// head in head axes (x forward, y right, z down): Fz > 0 tension; My > 0 the
// moment on a flexed head (flexion); Mx > 0 rolls the head toward its right
// (right ear down), as the neck's moment on a head bent toward its left
// shoulder. The case's channels carry these signs (their `sign`).
#pragma once
#include <string>
#include <vector>

#include "model/series.h"
#include "model/spec.h"
#include "score/injury.h"

namespace neckval {

// The class a channel role is prescribed, and what was done with it.
struct InjuryFilter {
    std::string role;     // "head_accel", "force", "moment", "nij"
    std::string channel;  // the case's channel
    int prescribed = 0;   // CFC
    bool applied = false;
    std::string note;  // "CFC 1000 applied (SAE J211-1 App. C)" or "prescribed CFC 1000, not applied: output at 2 kHz"
};

struct InjuryPeak {
    std::string name;     // "tension", "compression", "shear", "flexion", "extension", "lateral_moment"
    std::string unit;     // "N" or "N m"
    double value = 0;     // SI, positive (magnitude of the named sense)
    double time = 0;      // s
    std::string channel;  // what it is read from
    int cfc = 0;          // the class applied (0: unfiltered)
    bool at_end = false;  // the maximum is on the last sample: the run ends rising, not a peak
};

struct InjuryOutputs {
    bool present = false;
    std::vector<InjuryFilter> filters;
    bool has_hic = false;
    HicResult hic15{}, hic36{};
    double head_accel_peak_g = 0, head_accel_peak_time = 0;  // g, s: of the resultant used for HIC
    std::vector<InjuryPeak> neck;
    bool has_nij = false;
    NijIntercepts intercepts{};
    std::string intercept_set, nij_label;
    double nij_max = 0, nij_time = 0, nte = 0, ntf = 0, nce = 0, ncf = 0;
    std::string nij_mode;
    std::string note;  // the case's note: what is not computed and why
};

// The class prescribed (49 CFR 572.36(i), 571.208 S6.6(a)(1)): 1000 for
// head acceleration and neck forces, 600 for neck moments and the Nij channels.
int prescribedCfc(const std::string& role);

// Filters `y` (SI, uniform `dt`) at `cfc` if the rate allows it; says what
// was done either way.
std::vector<double> filterIfAllowed(const std::vector<double>& y, double dt, int cfc, InjuryFilter& f);

InjuryOutputs computeInjuryOutputs(const InjurySpec& spec, const Series& s);

}  // namespace neckval
