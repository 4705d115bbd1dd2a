// Truth data for hidden-effect tests on VDT B9 (seed 000 sec. 4) from a
// path the diagnosis does not use (issue 15): the planar torso-neck-head
// system of models/atb-torso-neck-head.toml as cases/vdt-10gz-b9 sets it up
// (table_4_2: the head/neck ball-and-socket HN locked, the neck/torso joint
// NP free to turn, with the ATB flexure k1 880 in-lb/deg, k2 5 in-lb/deg^2,
// and to slip, with the Voigt spring-damper), its equations of motion
// derived by hand (Lagrange's equations in closed scalar form, below) and
// solved by this file's own fixed-step integrator (Kutta's 3/8-rule
// fourth-order Runge-Kutta), not Simbody, not the builder, not
// model/force_laws, not diagnose/effects, and not the VDT L7 truth
// (truth/vdt_truth: Kane's method on complex-number particles, classic RK4,
// Gaussian elimination). Parameters are read from the parsed model spec;
// the chest pulse from the case's CSV (truth::loadVdtPulse: a = (c - 1) g0
// for an accelerometer column, linear between samples).
//
// Theory. World x forward, y up. The torso translates vertically (y_b(t),
// v_b, a_b the pulse); its frame feels the effective gravity gamma(t) =
// g0 + a_b downward. Coordinates: q1 the neck's angle at NP (about z,
// flexion negative), s the slip along the neck's axis (the neck frame's y),
// q2 the head's angle at HN relative to the neck; speeds u1, v, u2, w = u1 +
// u2. The neck's centre and HN lie on the slip axis at cN and pH from NP,
// so with e1 = (-sin q1, cos q1), n1 = de1/dq1 = (-cos q1, -sin q1):
//   r_N = L_N e1, L_N = s + cN;  r_k = L_J e1 + D_k, L_J = s + pH,
//   D_k = R(q1 + q2) d_k (head particle k at d_k = (dx, dy) in the head frame).
// With A = sum m_k (dx cos q2 - dy sin q2), B = sum m_k (dx sin q2 + dy cos q2)
// (dA/dq2 = -B, dB/dq2 = A), P = J_H + sum m_k |d_k|^2, M_H = sum m_k:
//   2T = (m_N + M_H) v^2 + (m_N L_N^2 + J_N + M_H L_J^2) u1^2 + P w^2
//        + 2 A v w + 2 L_J B u1 w,
// so the mass matrix in (u1, v, u2) is
//   M11 = m_N L_N^2 + J_N + M_H L_J^2 + P + 2 L_J B,  M12 = A,  M13 = P + L_J B,
//   M22 = m_N + M_H,  M23 = A,  M33 = P,
// and Lagrange's equations M u' + h = Q with (S = m_N L_N + M_H L_J)
//   h1 = 2 (S + B) v u1 + L_J A u2 (2 u1 + u2),
//   hs = -S u1^2 - B w^2,
//   h2 = 2 B v u1 - L_J A u1^2,
//   Q1 = gamma (S sin q1 - C) - tau_NP,  Qs = -gamma (m_N + M_H) cos q1 - F_NP,
//   Q2 = -gamma C - tau_HN,  C = sum m_k (dx cos(q1 + q2) - dy sin(q1 + q2)),
// each law RESISTIVE of its own coordinate: tau = k1 th + k2 th|th| + k3 th^3
// + c om (ATB flexure), F = k1 x + k2 x|x| + c1 v + c2 v|v| (SPDAMP). A
// locked coordinate is removed (held, rate 0); the reduced matrix is solved
// by Cholesky. Head cg acceleration: a_J = (v' - L_J u1^2) e1 + (L_J u1' +
// 2 v u1) n1, a = a_J + w' J D - w^2 D (J D = (-D_y, D_x)); head_accel_z =
// a_b + a_y (relative to gravity), head_accel_x = a_x, head_rotation =
// -(q1 + q2 - start), neck_slide = s, neck_force = -(the Voigt force).
// The energy balance is kept in the WORLD frame (the L7 truth's is in the
// torso's): E = T_world + g0 sum m y_world + V_elastic, and
//   E(t) - E(0) = W_input - W_dissipated + W_parameter,
// W_input = int F_y v_b dt the work of the torso on the neck at NP (F_y =
// sum m (a_b + y''_rel) + g0 sum m, from the particles' accelerations),
// W_dissipated the dampers' and friction's, W_parameter = int s'(t) U dt
// (a stiffness that changes in time works on its springs). v_b and y_b are
// integrated from the case's initial speed (direction x speed).
//
// How this truth differs from the fitted model: a different solver (a
// 3/8-rule RK4 at a fixed h = 10 us against rk-merson with error control
// at 1e-7) on hand-derived equations (the pulse linear between samples, as
// acceleration of the torso frame, where Simbody integrates the drive's
// prescribed motion); an added head mass is a second particle of the head;
// each mechanism is written here from its physical definition; the
// out-of-catalog ones (dry friction on the slip, a compression stop on the
// slip, the locked head/neck joint freed, velocity-squared damping on the
// NP pin) have no catalog effect. Limits: planar, rigid bodies, the stop
// linear elastic, dry friction smoothed below 5 mm/s (tanh).
#pragma once
#include <random>
#include <string>
#include <vector>

#include "model/spec.h"
#include "truth/biosid_truth.h"
#include "truth/vdt_truth.h"

namespace neckval::truth {

// SI, on t = k dt_out.
struct B9Trace {
    std::vector<double> t;
    std::vector<double> az, ax;  // head cg acceleration relative to gravity: vertical (up), forward [m/s^2]
    std::vector<double> rot;     // head pitch from its start, forward positive [rad] (the case's head_rotation)
    std::vector<double> slide;   // NP slip [m], negative = compression
    std::vector<double> force;   // NP Voigt force (the slip's law alone) [N], compression positive
    std::vector<double> rate;    // NP pin rate u1 [rad/s]
    // World-frame energy T + V_gravity + V_elastic and the three works of its balance [J];
    // empty for time_offset (a re-read trace).
    std::vector<double> energy, work_input, dissipated, work_parameter;
};

// The mechanisms this generator knows for VDT B9, by kind
// ("none", "in_catalog", "parameter_only", "out_of_catalog").
const std::vector<std::string>& listB9Mechanisms(const std::string& kind);

// Solves the truth of `model` (CaseSpec::modelFor of a B9 variant: its
// locks and law values) with step h [s] to tEnd [s], recording every
// outEvery steps; torso_v0 [m/s, up positive] is the torso's velocity at
// t = 0 (it moves only the world-frame energy, not the response).
B9Trace solveB9(const ModelSpec& model, const VdtPulse& pulse, const Mechanism& mech, double torso_v0 = 0,
                double h = 1e-5, double tEnd = 0.25, int outEvery = 10);

// sqrt(mean over head_accel_z, head_accel_x, head_rotation of
// (RMS(a - b) / RMS(b))^2): the change of the compared channels.
double calcB9RmsChange(const B9Trace& a, const B9Trace& b);

struct B9Draw {
    Mechanism mechanism;
    B9Trace clean;
    double rms_change = 0;
    int attempts = 0;
};
// Mechanism `id` with sizes drawn from g over the catalog's bounds (typed
// in here, not read from diagnose/effects), redrawn up to 30 times until it
// changes the compared channels' RMS by min_rms (the last is kept).
B9Draw drawB9(const ModelSpec& model, const VdtPulse& pulse, const std::string& id, std::mt19937_64& g,
              const B9Trace& nominal, double min_rms = 0.05);

}  // namespace neckval::truth
