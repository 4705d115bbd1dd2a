// A linearly implicit (Rosenbrock-W) integrator for stiff Simbody models
// (issue 20 part 2): the NBDL 10-body model's fastest modes are the light
// vertebrae's element damping (real eigenvalues near -1e4 1/s,
// bench/README.md "Where the NBDL steps go"), which hold an explicit
// method's step to its stability limit, not its accuracy.
//
// Method: ROS34PW2 (Rang & Angermann 2005, BIT 45:761): 4 stages, order 3
// with an embedded order-2 solution for the error estimate, L-stable,
// stiffly accurate, and a W-method: its order holds for ANY matrix W in
// place of the Jacobian, so the Jacobian may be old (reused over many
// steps) and the explicit time dependence (the prescribed base) needs no
// df/dt term. Stage i solves
//   (I - h gamma J) k_i = h f(t + alpha_i h, y + sum_j alpha_ij k_j) + h J sum_j gamma_ij k_j,
// y1 = y + sum b_i k_i, error = sum (b_i - bhat_i) k_i.
// State y: the q and u of every mobilizer whose motion is not prescribed,
// and the continuous z (muscle activations); the prescribed base is applied
// from the time at each evaluation (System::prescribe). f = (qdot, udot,
// zdot) through Simbody's realize. J from the structure (below), rebuilt
// after every accepted step at no realization; each stage's linear system is
// reduced to the nu x nu symmetric M + h gamma D + (h gamma)^2 K (LDLT,
// 48 x 48 for the NBDL model), refactored when h or J changes.
// Error norm: root mean square of err_i / (accuracy (|y_i| + 1)).
// Step-size control: h *= clamp(0.9 err^(-1/3), 0.2, 2), no growth right
// after a rejection; a step cut short to end on a stop does not set the next
// step's size.
// Limits: no quaternions (nq == nu for every free mobilizer, checked), no
// constraints, no event handlers (the models have none: breakpoints end the
// steps instead); auto-update discrete variables are updated after each
// accepted step as Simbody's integrators do.
#pragma once
#include <Simbody.h>

#include <functional>
#include <memory>
#include <string>

namespace neckval {

class RosenbrockWIntegrator {
public:
    // The stiff forces' generalized stiffness K and damping D (nu x nu) at a
    // state (the 6x6 elements: SimbodyModel::calcElementStiffnessDamping).
    // J = [0 I 0; -M^-1 K  -M^-1 D 0; 0 0 0] on (free q, free u, z), M from
    // Simbody's calcM: gravity, the velocity terms, the muscles, dM/dq and
    // the activations' own dynamics left out (a W-method keeps its order
    // with any J; what it needs J for is the stiff part's stability).
    // Forward differences of f instead (96 realizations per Jacobian) cost
    // more than they saved (bench/README.md).
    using StiffnessDamping = std::function<void(const SimTK::State&, SimTK::Matrix& K, SimTK::Matrix& D)>;
    RosenbrockWIntegrator(const SimTK::MultibodySystem& sys, double accuracy, double t_end,
                          StiffnessDamping structured);
    ~RosenbrockWIntegrator();
    void initialize(const SimTK::State& s0);
    // One accepted internal step toward t_stop (never past it); the state
    // after it is realized through Acceleration.
    void stepTo(double t_stop);
    bool isSimulationOver() const;
    double getTime() const;
    const SimTK::State& getState() const;
    int getNumStepsTaken() const;
    int getNumRealizations() const;  // every derivative evaluation (the Jacobian takes none)
    int getNumJacobians() const;     // built (no realizations: from K, D and M)
    int getNumRejected() const;      // attempts the error control rejected (3 realizations each)

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace neckval
