// Injury criteria: HIC (head), Nij and peak neck loads (Hybrid III 50th male).
#pragma once

#include <string>
#include <vector>

namespace neckval {

// Head Injury Criterion, HIC = max over t1 < t2, t2 - t1 <= max_window_s, of
//   (t2 - t1) * [ (1/(t2 - t1)) * integral_t1^t2 a dt ]^2.5
// with a the RESULTANT head acceleration in g (not m/s^2!) and t in s.
// The signal is taken as linear between samples and integrated exactly
// (cumulative trapezoid). The maximum is exact over (1) every window whose
// ends are samples and (2) every window of width exactly max_window_s at any
// position (the optimum of the width-limited case, solved in closed form per
// segment). An unconstrained optimum whose ends fall between samples is
// found to within the sample grid (relative error O((dt/window)^2)).
// Windows with a non-positive integral are skipped (HIC = 0 if all are).
// max_window_s: 0.015 for HIC15, 0.036 for HIC36.
struct HicResult {
    double hic, t1, t2;       // HIC dimensionless (by convention, from g and s); t1, t2 in s
    double window_max;        // s, the max_window_s used
    double mean_accel_g = 0;  // g, mean acceleration over [t1, t2]
    std::string units = "HIC from acceleration in g and time in s; t1, t2, window_max in s";
};
HicResult calcHic(const std::vector<double>& t, const std::vector<double>& a_res_g,
                  double max_window_s);

// Hybrid III 50th male Nij intercepts (FMVSS 208, in-position) and the
// upper-neck load cell to occipital condyle distance.
struct NijIntercepts {
    double tension_N = 6806;
    double compression_N = 6160;
    double flexion_Nm = 310;
    double extension_Nm = 135;
    double condyle_offset_m = 0.01778;
};

// Nij(t) = Fz/Fzc + Moc/Myc, Moc = My - condyle_offset_m * Fx, with the
// intercept chosen by the signs at each sample. Sign convention SAE J211
// upper neck: Fz > 0 tension, My > 0 flexion (and so Moc > 0 flexion); Fx
// in N, Fz in N, My in N m. Fz = 0 counts as tension, Moc = 0 as flexion.
// mode: "NTE" tension-extension, "NTF" tension-flexion, "NCE"
// compression-extension, "NCF" compression-flexion. nij: Nij at every
// sample (dimensionless). Per-mode maxima (0 if the mode never occurs).
struct NijResult {
    double nij_max, time;  // dimensionless, s
    std::string mode;
    std::vector<double> nij;
    double nte = 0, ntf = 0, nce = 0, ncf = 0;
    std::vector<double> moc_Nm;  // occipital condyle moment, N m
};
NijResult calcNij(const std::vector<double>& t, const std::vector<double>& Fx_N,
                  const std::vector<double>& Fz_N, const std::vector<double>& My_Nm,
                  const NijIntercepts& intercepts = {});

// Peak upper-neck loads (samples, first occurrence on ties). Forces in N,
// moments in N m, times in s; SAE J211 upper-neck signs (Fz > 0 tension,
// My > 0 flexion, Mx > 0 the head bent toward its left shoulder). Each
// peak is the maximum of its sense, reported positive: 0 at t[0] if the
// sense never occurs. A peak is present when its channels are given (an
// empty series: not measured).
struct NeckPeak {
    bool present = false;
    double value = 0;     // N or N m
    double time = 0;      // s
    bool at_end = false;  // value > 0 on the last sample: the run ends rising, no peak
};
struct NeckPeaks {
    NeckPeak tension;             // max Fz
    NeckPeak compression;         // max -Fz
    NeckPeak shear;               // max |(Fx, Fy)| (Fx or Fy alone: its magnitude)
    NeckPeak flexion;             // max Moc, Moc = My - condyle_offset_m Fx (My alone without Fx)
    NeckPeak extension;           // max -Moc
    NeckPeak lateral_bent_left;   // max Mx
    NeckPeak lateral_bent_right;  // max -Mx
};
// The upper-neck channels on the time grid t; an empty one is not measured.
struct NeckLoadSeries {
    std::vector<double> Fx_N, Fy_N, Fz_N, Mx_Nm, My_Nm;
    double condyle_offset_m = 0.01778;  // m, load cell to occipital condyles (0: My as measured)
};
NeckPeaks calcNeckPeaks(const std::vector<double>& t, const NeckLoadSeries& loads);
// Fx, Fz and My all given (no Fy, no Mx).
NeckPeaks calcNeckPeaks(const std::vector<double>& t, const std::vector<double>& Fx_N,
                        const std::vector<double>& Fz_N, const std::vector<double>& My_Nm,
                        double condyle_offset_m = 0.01778);

}  // namespace neckval
