// Truth data for hidden-effect tests on the NBDL frontal cases (seed 002's
// de Jager 10-body head-neck model, models/dejager-10body.toml) from a path
// the diagnosis does not use (issue 15): the sagittal (x-z-pitch) reduction
// of the model, each moving body in ABSOLUTE planar coordinates, the forces
// written here from their physical definition, integrated by this file's
// own fixed-step RK4. Not Simbody, not the builder, not model/spatial_laws,
// not model/drive, not diagnose/effects. Parameters are read from the
// parsed model spec (masses, centres, Iyy, the joints' rest poses, the 6x6
// coefficients and A, the muscle points, areas and law); the T1 x pulse
// (for base_rotation the T1 pitch, for t1_motion also the T1 z) from the
// case's CSVs here.
//
// Theory. Lab x forward, z up, pitch theta about y (positive: z toward x,
// flexion). R(th) maps a body's (x, z) to the lab: (c x + s z, -s x + c z).
// Every moving body (C7 .. head) has coordinates (o_x, o_z, th) of its
// frame's origin; its particles (the cg with central Iyy, and for
// added_head_mass a second point mass) give the 3x3 mass block
//   [m 0 Sz; 0 m -Sx; Sz -Sx J_o],  S = sum m_k R d_k,  J_o = sum J_k + m_k |d_k|^2
// and the bias -w^2 S (Newton-Euler of a planar rigid body about a point
// that is not its centre); the blocks are independent (no joint
// constraints: every joint is a 6-dof element), so the mass matrix is
// block diagonal and each block is solved by Cramer's rule. The base (T2,
// T1 welded at its rest pose) is prescribed: x_b(t) the exact double
// integral of the T1 x acceleration, linear between the CSV's samples
// (from rest), for base_rotation a pitch th_b(t) about T1's rest origin,
// and for t1_motion that pitch and a lift z_b(t) along lab z (the double
// integral of the case's [[input.extra]] z table): every base point at
// pivot + (x_b, z_b) + R(th_b) (p0 - pivot).
// The 6x6 element of a joint between P (lower) and C (upper): the rest
// frame F at o_P + R(th_P) s (s = p_parent), turned by th_F = th_P +
// rest_angle_y; deformation t = R(th_F)^T (o_C - o_F), phi = th_C - th_F,
// rates their time derivatives (F rotating with P). Load
// f = A (K q + D qdot) on q = (t_x, t_z, phi_y): K's bilinear diagonal
// (k11, k33, k55 by sign) and the sagittal couplings k13, k15, k35; D =
// diag(d11, d33, d55); f resists: -R(th_F) (f_x, f_z) at o_C and -m_y on C,
// the opposite on P at the same point (the work-conjugate of a translation
// measured in F). Its elastic energy is A (sum 1/2 k_ii q_i^2 + sum k_ij q_i q_j).
// A passive muscle is a two-point line between body-fixed points (3-D: the
// lateral offset y of each point is constant in a sagittal motion, so the
// length is sqrt(dx^2 + dy^2 + dz^2) and a mirrored pair's lateral forces
// cancel); tension area * sigma(e), e = L / L0 - 1 (L0 the length at the
// rest pose), sigma = k e / (1 - e / a) for 0 < e <= e_c = cap a, its
// tangent beyond, 0 in compression; energy area L0 int sigma de =
// area L0 k (-a e - a^2 ln(1 - e / a)) (+ the tangent's part).
// Active muscles (mechanism active_muscles, issue 14): beside the passive
// tension, every line carries a Hill-type contractile tension
// F_a = a f_L(L / L0) f_V(v) sigma_max area (rigid tendon, no pennation,
// L_opt = L0), f_L = exp(-(l - 1)^2 / gamma), v = (dL/dt) / ((0.25 +
// 0.75 a) v_max L0); f_V for shortening Hill's hyperbola (f + Af)(s + Af)
// = Af (1 + Af) on s = -v (0 beyond s = 1), for lengthening f = Flen -
// (Flen - 1)^2 / (Flen - 1 + (2 + 2/Af) v) (Thelen 2003's eq. 6 solved for
// f). Each muscle's activation a is an RK4 state, da/dt = max(u - a, 0) /
// tau_act + min(u - a, 0) / tau_deact, from a(0) = the bracing level;
// the excitation u = bracing before t_r = onset + delay, the reflex level
// from t_r on (clamped to [0, 1]). The constants (sigma_max, gamma, v_max,
// Af, Flen, tau_act, tau_deact, onset) are the model's [muscle_active]
// numbers; bracing, reflex and delay the mechanism's.
// Energy: E = T + V_g + U_el; dE/dt = P_in - P_d + dU/dt|explicit + P_m, with
// P_in = -sum (force on the base) . (velocity of its point) the work of
// the prescribed base, P_d the elements' (and friction's) dissipation and
// P_m = -sum F_a dL/dt the contractile elements' work on the bodies (an
// input of the muscles' chemical energy, positive while they shorten under
// tension, negative while they are stretched: not counted as dissipation);
// the integrals (and the explicit one, for A(t)) are extra RK4 states.
//
// How this truth differs from the fitted model (Simbody 3-D, Bushing
// mobilizers in joint coordinates, a Rosenbrock-W integrator with error
// control at accuracy 3e-6, the catalog's effect edits of the spec): a
// planar reduction (3 of 6 dof per body: exact for this symmetric sagittal
// motion, where y, roll and yaw stay zero), different coordinates (absolute
// body coordinates, forces between bodies, not relative joint coordinates
// with mobility forces), a different integrator (classic RK4 at a fixed
// h = 10 us), the pulse integrated by this file (piecewise linear in a,
// as the CSV is read); an added head mass is a second particle in the
// sums, not a recombined mass, centre and inertia, and the head sensor
// stays at the head's own cg; upper_joint_nonlinear's end-range moment is
// a moment between the absolute head and C1 on the element's flexion
// angle (not a Simbody mobility force); active_muscles: the contractile
// equations written here, in forms equivalent to model/muscle_hill's but
// not its code (the shortening branch as Hill's hyperbola (f + Af)(s + Af)
// = Af (1 + Af), the lengthening branch solved from Thelen's v(f), the
// activation rate as the sum of two rectified parts, not a branch on
// u > a), the lengthening rate dL/dt = d . (v_i - v_o) / L of each line
// from the absolute bodies' velocities (Simbody: station velocities in its
// joint-coordinate tree), the activations RK4 states beside the bodies'
// (Simbody: z states of its force subsystem under the Rosenbrock-W error
// control), the excitation's step at the reflex time met by splitting the
// RK4 step that holds it (Simbody: an integrator breakpoint); each mechanism is written here from its
// physical definition; the out-of-catalog ones (dry friction at every
// level, the chin meeting the chest, a flexion stop at one level) have no
// catalog effect.
// Limits: the bodies named `head` and `T1` (the model file's names) are
// the head and the welded T1; the model as the baseline variant has it
// ([muscle_active] off: the contractile elements only through the
// active_muscles mechanism, its constants read from that section; the
// nominal initial geometry, not the gravity equilibrium, so a bracing
// level loads the neck from t = 0, as the catalog's effect on the baseline
// does; no [[input.extra]] motion but the t1_motion mechanism's own); the dry
// friction is smoothed below 0.5 rad/s (tanh) so that RK4 sees a smooth
// moment; the stop and the chin contact are linear elastic, the contact a
// moment between the head and T1 (not a force at a chin point).
#pragma once
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "model/spec.h"
#include "truth/biosid_truth.h"

namespace neckval::truth {

// A prescribed base acceleration, linear between samples, integrated
// exactly (its speed and position from rest at t = 0; held after the last sample).
struct NbdlPulse {
    std::vector<double> t, a;    // s, m/s^2 (or rad/s^2)
    std::vector<double> vs, xs;  // speed and position at the samples
    double accel(double t) const;
    double vel(double t) const;
    double pos(double t) const;
};
// Column `column` (its unit in the header: "[g]" = 9.80665 m/s^2, or
// "[rad/s^2]") of the CSV `path`, time in "[ms]" or "[s]".
NbdlPulse loadNbdlColumn(const std::string& path, const std::string& column);
// The case's input (T1 x), and its [diagnosis] base_rotation file (T1 pitch).
NbdlPulse loadNbdlPulse(const CaseSpec& cs);
NbdlPulse loadNbdlRotation(const CaseSpec& cs);

// SI, on t = k dt_out; head channels as the case defines them.
struct NbdlTrace {
    std::vector<double> t;
    std::vector<double> ax, az, ares;                        // head cg kinematic acceleration, lab x, z, |(x, z)| [m/s^2]
    std::vector<double> alpha;                               // head angular acceleration about y [rad/s^2]
    std::vector<double> dx, dz;                              // head cg from rest relative to T1's origin, lab axes [m]
    std::vector<double> rot, neck, lag;                      // head pitch, neck line T1 -> C0-C1 angle, neck - head [rad]
    std::vector<double> fx, fz, my;                          // upper neck force on the head (head x; head z down = tension +) [N], C0C1 element m_y [N m]
    std::vector<double> my_c7t1;                             // C7-T1 element m_y [N m]
    std::vector<double> flexion_peak;                        // per element (model order): max phi_y over the record [rad]
    std::vector<double> energy;                              // T + V_g + U_el [J]
    std::vector<double> work_in, dissipated, work_explicit;  // int P_in, int P_d, int dU/dt|explicit [J]
    std::vector<double> work_muscle;                         // int P_m: the contractile elements' work on the bodies [J]
    // The case's compared channel `name` (SI), or throws.
    const std::vector<double>& channel(const std::string& name) const;
};

// The mechanisms this generator knows for NBDL frontal, by kind.
const std::vector<std::string>& listNbdlMechanisms(const std::string& kind);
// Those of them added after the truth bench's draws were first numbered
// (active_muscles, then shear_compliance and t1_motion): the bench's
// default list puts them after every kind, in this order, so that a seed's
// draws 0-12 (one cycle of the 13 before) and 13 keep their mechanism
// (bench/README.md reruns such indices); the cycle is 16.
const std::vector<std::string>& listNbdlLateMechanisms();

struct NbdlInputs {
    NbdlPulse slide;            // base x acceleration
    NbdlPulse rotation;         // base pitch acceleration (base_rotation, t1_motion)
    NbdlPulse lift;             // base z acceleration (t1_motion: the case's [[input.extra]] translation)
    std::vector<double> pivot;  // lab (x, z) of the base_rotation pivot's (T1's) rest origin
};
NbdlInputs loadNbdlInputs(const CaseSpec& cs);

// Solves the truth of `mech` on `model` (the case's baseline model,
// CaseSpec::modelFor) with step h [s] to tEnd [s], recording every
// outEvery steps. Mechanism "none" is the model as written.
NbdlTrace solveNbdl(const ModelSpec& model, const NbdlInputs& in, const Mechanism& mech, double h = 1e-5,
                    double tEnd = 0.299, int outEvery = 50);

// sqrt(mean over the compared channels of (RMS(a - b) / RMS(b))^2) on t <= t_scored.
double calcNbdlRmsChange(const NbdlTrace& a, const NbdlTrace& b, const std::vector<std::string>& channels,
                         double t_scored);

struct NbdlDraw {
    Mechanism mechanism;
    NbdlTrace clean;
    double rms_change = 0;
    int attempts = 0;
};
// Mechanism `id` with sizes drawn from g over the catalog's bounds (typed
// in here, not read from diagnose/effects), redrawn up to 30 times until it
// changes the compared channels' RMS by min_rms (the last is kept).
NbdlDraw drawNbdl(const ModelSpec& model, const NbdlInputs& in, const std::string& id, std::mt19937_64& g,
                  const NbdlTrace& nominal, const std::vector<std::string>& channels, double t_scored,
                  double min_rms = 0.05);

}  // namespace neckval::truth
