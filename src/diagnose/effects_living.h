// Effects of the living neck (issue 14 part 5): the why_not, parameters and
// model edit of two catalog entries (diagnose/effects.cpp's table calls them).
//  active_muscles: the model's Hill contractile elements switched on
//    ([muscle_active], model/muscle_hill.h) with a fitted bracing level,
//    reflex level and reflex delay; vanishes at bracing = reflex = 0 (no
//    active force). The start stays the model's (nominal or equilibrium).
//  upper_joint_nonlinear: the upper joint's 6x6 element keeps a fraction
//    `factor` of its flexion stiffness (k55_pos, k55_neg), and a
//    neutral_zone law (model/force_laws.h) on its flexion angle adds a
//    quadratic stiffening k_end beyond +/- width: compliant about neutral,
//    stiff at the end of the range (seed 002 Discussion: a more compliant
//    C0-C1 with the sigmoidal shape of refs 29, 33). Vanishes at factor 1,
//    k_end 0.
//  segment_end_stiffening: every 6x6 element keeps a fraction `factor` of
//    its bending stiffness about the case's bending_axis (k44 for x, k55_pos
//    and k55_neg for y), and a neutral_zone law on that angle (phi_x:
//    coordinate rotation_x; phi_y) adds A_j k_end (|phi| - width)^2 beyond
//    +/- width, A_j the level's factor: each motion segment compliant about
//    neutral and stiff toward the end of its range, the whole neck's version
//    of upper_joint_nonlinear (the seed's refs 29, 33, 34 on motion
//    segments; a cadaver's neck has no muscle tone to hide its neutral
//    zone). Vanishes at factor 1, k_end 0. Limits: symmetric, elastic, one
//    axis per case (an oblique load bends about both).
//  shear_compliance: every 6x6 element keeps a fraction `factor` of its
//    anterior-posterior shear stiffness (k11_pos for t_x >= 0, k11_neg for
//    t_x < 0; the couplings k13, k15 and the damping d11 unchanged): seed
//    002's k11 is "based on thoracic motion segments", and cervical segments
//    are considerably less stiff than thoracic ones in every mode but
//    compression (Moroney et al. 1988, J Biomech 21:769, abstract). The
//    mechanism the NBDL 15 g head-lag study found decisive (README there,
//    variant active_shear). Vanishes at factor 1. Lower bound 0.1: each
//    element must stay positive definite; its sagittal block (t_x, t_z,
//    phi_y with k13, k15, k35) loses that below k15^2-type limits, 0.086 on
//    the t_x < 0, t_z >= 0, phi_y >= 0 branch of seed 002's K (by hand
//    from the leading minors; tests/diagnosis/test_effects_living.cpp checks
//    it on the built model at 0.1 and its loss at 0.05).
#pragma once
#include <string>
#include <vector>

#include "diagnose/effects.h"

namespace neckval {

std::string findActiveMusclesProblem(const ModelSpec& m);  // "" when it applies
std::vector<EffectParam> getActiveMusclesParams();
void applyActiveMuscles(ModelSpec& m, const std::vector<double>& v, const std::string& why);

std::string findUpperNonlinearProblem(const ModelSpec& m, const std::string& joint);
std::vector<EffectParam> getUpperNonlinearParams();
void applyUpperNonlinear(ModelSpec& m, const std::string& joint, const std::vector<double>& v, const std::string& why);

std::string findSegmentStiffeningProblem(const ModelSpec& m, const std::string& axis);
std::vector<EffectParam> getSegmentStiffeningParams();
void applySegmentStiffening(ModelSpec& m, const std::string& axis, const std::vector<double>& v, const std::string& why);

std::string findShearComplianceProblem(const ModelSpec& m);
std::vector<EffectParam> getShearComplianceParams();
void applyShearCompliance(ModelSpec& m, const std::vector<double>& v, const std::string& why);

}  // namespace neckval
