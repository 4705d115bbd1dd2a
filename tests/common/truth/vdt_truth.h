// Truth data for hidden-effect tests on VDT L7 (seed 000) from a path the
// diagnosis does not use (issue 15): the planar torso-neck-head system of
// models/atb-torso-neck-head.toml with its equations of motion derived by
// hand (Kane's method, below) and solved by this file's own fixed-step RK4
// (the classic RK4 of truth::stepRk4 on an 8-state vector), not Simbody, not the
// builder, not model/force_laws, not diagnose/effects. Parameters are read
// from the parsed model spec (masses, centres, inertias, the neck length,
// the slip axis, the laws' coefficients, the locks); the chest pulse is read
// from the case's CSV here (a = (c - 1) g0 for an accelerometer column), not
// through model/drive.
//
// Theory. Planar, world x forward, y up; a point is the complex number
// x + i y, dot(a, b) = Re(conj(a) b). The torso (prescribed) translates
// vertically with acceleration a_b(t); in its frame every particle feels
// g_eff = g - i a_b (for an accelerometer column c in g: g_eff = -i c g0,
// free fall 0). Generalized coordinates (the model's): q1 the neck's pin
// angle at NP, s the slip along the neck's axis (unit complex `ax` in the
// neck frame), q2 the head's pin angle at HN relative to the neck; speeds
// u1, v, u2. With E1 = exp(i q1), E12 = exp(i (q1 + q2)), the neck centre
// r_N = (s ax + c_N) E1 and a head particle r_k = (s ax + p_H) E1 + d_k E12
// (p_H the HN joint in the neck frame, d_k the particle in the head frame).
// Partial velocities (q1, s, q2): neck {i (s ax + c_N) E1, ax E1, 0}, head
// particle {i (s ax + p_H) E1 + i d_k E12, ax E1, i d_k E12}; partial angular
// velocities neck {1, 0, 0}, head {1, 0, 1}. Accelerations with u' = 0:
// neck 2 i u1 v ax E1 - u1^2 (s ax + c_N) E1; head particle
// 2 i u1 v ax E1 - u1^2 (s ax + p_H) E1 - (u1 + u2)^2 d_k E12. Kane:
// sum_b m_b dot(V_bj, a_b) + J_b w_bj alpha_b = sum_b m_b dot(V_bj, g_eff) + Q_j
// with Q = (-tau_NP, -F_slip, -tau_HN), each law RESISTIVE of its own
// coordinate: tau = k1 th + k2 th|th| + k3 th^3 + c om (ATB flexure, seed
// 000 Table 2.2 with the sec. 2 k1), F = k1 x + k2 x|x| + c1 v + c2 v|v|
// (SPDAMP, seed 000 App. B). A locked coordinate is removed (held at its
// initial value, rate 0): the reduced mass matrix is solved by Gaussian
// elimination. Outputs: head_accel_z = a_b + Im(a_head cg) (relative to
// gravity), head_accel_x = Re(a_head cg), head_rotation = -(q1 + q2),
// neck_slide = s, neck_force = -F_slip (compression positive), all SI.
// Checks (tests/sim/test_vdt_independent.cpp): against neckval's Simbody
// simulation of both variants, and the energy balance
// T + V(t) = E(0) + int dV/dt|explicit dt - int P_dissipated dt, both
// integrals carried as extra RK4 states.
//
// How this truth differs from the fitted model: a different solver (RK4
// at a fixed h = 10 us against rk-merson with error control at 1e-5) and
// hand-derived equations in the same coordinates, solved in the torso's
// frame (the pulse enters only as that frame's acceleration, read from the
// CSV and linear between samples, the same pulse the drive integrates
// exactly for Simbody's prescribed motion); an added head mass is a second particle of the head (a mass
// of its own in the sums), not a recombined mass, centre and inertia; each
// mechanism is written here from its physical definition, and the
// out-of-catalog ones (dry friction on the slip, a compression stop on the
// slip, the locked rotations freed) have no catalog effect.
// Limits: planar; the head is rigid; the stop is linear elastic; dry
// friction is smoothed below 5 mm/s (tanh) so that RK4 sees a smooth force.
#pragma once
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "model/spec.h"
#include "truth/biosid_truth.h"

namespace neckval::truth {

// The chest pulse as the truth reads it: the torso's vertical kinematic
// acceleration a_b(t) [m/s^2], linear between the CSV's samples, and its
// slope (piecewise constant).
struct VdtPulse {
    std::vector<double> t, a;
    double accel(double t) const;
    double slope(double t) const;
};
// Reads cases/<case>/<input.file>: column `input.column`, in g; an
// accelerometer column (free fall 0) becomes a_b = (c - 1) g0, g0 = |gravity|.
VdtPulse loadVdtPulse(const CaseSpec& cs);

// SI, on t = k dt_out.
struct VdtTrace {
    std::vector<double> t;
    std::vector<double> az, ax;                     // head cg acceleration relative to gravity: vertical (up) and forward [m/s^2]
    std::vector<double> rot;                        // head pitch from its start, forward positive [rad] (the case's head_rotation)
    std::vector<double> slide;                      // NP slip [m], negative = compression
    std::vector<double> force;                      // NP Voigt force (the slip's law, without a stop or friction) [N], compression positive
    std::vector<double> energy;                     // T + V (V with g_eff at t, elastic energies of the laws and the stop) [J]
    std::vector<double> work_explicit, dissipated;  // int dV/dt|explicit dt, int P_dissipated dt [J]
    // energy, work_explicit and dissipated are empty for time_offset (a re-read trace).
};

// The mechanisms this generator knows for VDT L7, by kind.
const std::vector<std::string>& listVdtMechanisms(const std::string& kind);

// Solves the truth of `m` (the case's model for its variant: ModelSpec from
// CaseSpec::modelFor, whose locks and law values it reads) with step h [s]
// to tEnd [s], recording every outEvery steps. Mechanism "none" is the
// model as written.
VdtTrace solveVdt(const ModelSpec& model, const VdtPulse& pulse, const Mechanism& mech, double h = 1e-5,
                  double tEnd = 0.25, int outEvery = 10);

// RMS(a.az - b.az) / RMS(b.az): the change of the compared channel.
double calcVdtRmsChange(const VdtTrace& a, const VdtTrace& b);

// The sizes of the mechanisms the VDT L7 and B9 truths share, drawn over
// the catalog's bounds on the VDT cases' 0-250 ms scoring interval (onsets
// 0.05-0.9 and 0.05-1.0 of it; typed in here, not read from
// diagnose/effects) or, for friction and the stop, relative to the
// effect-free slip and force; empty for any other id (it draws nothing).
std::vector<std::pair<std::string, double>> drawVdtSizes(const std::string& id, std::mt19937_64& g,
                                                         const std::vector<double>& slide,
                                                         const std::vector<double>& force);

// Redraws: calls draw() (make a mechanism, solve it, return its RMS change)
// until it returns >= min_rms, up to 30 times (once for "none"); returns the attempts.
template <class F>
int redrawVdt(const std::string& id, double min_rms, F draw) {
    for (int a = 1;; ++a)
        if (draw() >= min_rms || id == "none" || a >= 30) return a;
}

struct VdtDraw {
    Mechanism mechanism;
    VdtTrace clean;
    double rms_change = 0;
    int attempts = 0;
};
// Mechanism `id` with sizes drawn from g over the catalog's bounds (typed
// in here, not read from diagnose/effects), redrawn up to 30 times until it
// changes head_accel_z's RMS by min_rms (the last is kept).
VdtDraw drawVdt(const ModelSpec& model, const VdtPulse& pulse, const std::string& id, std::mt19937_64& g,
                const VdtTrace& nominal, double min_rms = 0.05);

}  // namespace neckval::truth
