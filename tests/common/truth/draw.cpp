#include "truth/draw.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "truth/util.h"

namespace neckval::truth {
namespace {

// How each truth differs from what the diagnosis fits (Simbody, rk-merson
// at accuracy 1e-5, the nine_parameter law, the catalog's effect edits).
const char* kCommon = "own RK4 (h = 10 us) on seed 003's equations, not Simbody; ";

Mechanism makeMechanism(const std::string& id, std::mt19937_64& g, const Trace& nominal) {
    Mechanism m;
    m.id = id;
    m.expected = id;
    m.kind = "in_catalog";
    std::string d;
    if (id == "none") {
        m.kind = "none";
        d = "sim2 as the case has it";
    } else if (id == "stiffness_decay") {
        m.params = {{"t0", uni(g, 10, 180)}, {"ratio", logUni(g, 1e-3, 0.9)}, {"tau", logUni(g, 1, 40)}};
        d = "the elastic torque scaled by r + (1 - r) exp(-(t - t0) / tau) after t0";
    } else if (id == "damping_ramp") {
        m.params = {{"factor", logUni(g, 1.1, 10)}, {"t0", uni(g, 10, 200)}};
        d = "c(t) = c0 (1 + (f - 1) min(t, t0) / t0)";
    } else if (id == "bilinear_stiffness") {
        m.params = {{"ratio", logUni(g, 1.5, 20)}, {"break", uni(g, 5, 80)}};
        d = "loading slope k2 = ratio k1 beyond the break";
    } else if (id == "hysteresis") {
        m.params = {{"ratio", uni(g, 0.2, 0.95)}};
        d = "unloading curve r L, left along an 8 k1 line from the last loading point (own anchor update per step)";
    } else if (id == "hysteresis_smooth") {
        m.params = {{"ratio", uni(g, 0.2, 0.95)}};
        d = "the smooth hysteresis form: unloading and reloading on a power curve (|th| / th_peak)^(1 / r) "
            "below the last peak, no linear unloading slope (in the catalog since stop 24; own anchor update per step)";
    } else if (id == "added_head_mass") {
        m.params = {{"mass", logUni(g, 0.05, 2)}, {"dx", uni(g, -50, 50)}};
        d = "a second particle on the head's x axis (the equations' mass sums), not a recombined mass, centre and inertia";
    } else if (id == "time_offset") {
        m.params = {{"dt", uni(g, -10, 10)}};
        d = "the response read at t - dt from the integrated truth, held before impact";
    } else if (id == "upper_joint_compliance") {
        m.params = {{"factor", logUni(g, 0.05, 0.95)}};
        d = "HN's elastic torque scaled, NP's kept";
    } else if (id == "scales") {
        m.kind = "parameter_only";
        m.expected = "recalibrate";
        m.params = {{"stiffness", uni(g, 0.6, 1.6)}, {"damping", uni(g, 0.6, 1.6)}};
        d = "both joints' stiffness and damping scaled (the case's free parameters): a recalibration";
    } else if (id == "coulomb_friction") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        m.params = {{"torque", peakAbs(nominal.hn) * logUni(g, 0.01, 0.1)}};
        d = "dry friction T tanh(om / 0.02 rad/s) on both joints (no catalog effect)";
    } else if (id == "joint_stop") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        // HN carries about half of hp_rotation (two equal joints in series).
        m.params = {{"angle", 0.5 * peakAbs(nominal.hp) * 180 / M_PI * uni(g, 0.6, 0.9)}, {"k", logUni(g, 20, 200)}};
        d = "a stop on HN only, k_stop beyond the angle on top of sim2's law (the catalog's break acts on both joints)";
    } else if (id == "rotational_quadratic_damping") {
        // In the catalog since 2026-12-24 (rotational_quadratic_damping, one
        // c2 on every damped pin); out of it before.
        m.expected = "rotational_quadratic_damping";
        // c2 om|om| equal to f times the linear term at 10 rad/s (about the peak relative rate).
        m.params = {{"c2", logUni(g, 0.3, 3) * 0.049 * 180 / M_PI / 10}};
        d = "velocity-squared damping c2 om|om| on both pins, added to the truth's own torque (the catalog adds a law beside sim2's)";
    } else if (id == "head_inertia") {
        m.kind = "out_of_catalog";
        m.expected = "unexplained";
        m.params = {{"factor", logUni(g, 0.4, 2.5)}};
        d = "the head's mass redistributed: its central inertia scaled, mass and centre kept";
    } else {
        throw std::invalid_argument("unknown truth mechanism '" + id + "'");
    }
    m.differs = std::string(kCommon) + d;
    return m;
}

}  // namespace

double calcRmsChange(const Trace& a, const Trace& b) {
    double sum = 0;
    for (int c = 0; c < 2; ++c) {
        const auto& ya = c ? a.hn : a.hp;
        const auto& yb = c ? b.hn : b.hp;
        double sd = 0, sb = 0;
        for (size_t k = 0; k < std::min(ya.size(), yb.size()); ++k) {
            sd += (ya[k] - yb[k]) * (ya[k] - yb[k]);
            sb += yb[k] * yb[k];
        }
        sum += sd / sb;
    }
    return std::sqrt(sum / 2);
}

Draw drawBiosid(const BaseDrive& drive, const std::string& id, std::mt19937_64& g, const Trace& nominal,
                double min_rms) {
    Draw d;
    for (d.attempts = 1;; ++d.attempts) {
        d.mechanism = makeMechanism(id, g, nominal);
        d.clean = solveBiosid(drive, d.mechanism);
        d.rms_change = calcRmsChange(d.clean, nominal);
        if (id == "none" || d.rms_change >= min_rms || d.attempts >= 30) break;
    }
    return d;
}

}  // namespace neckval::truth
