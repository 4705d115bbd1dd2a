# Both run a full 200 ms BioSID simulation (a few seconds each in Release).
neckval_add_test(test_biosid_energy test_biosid_energy.cpp LIBS neckval_sim neckval_io)
neckval_add_test(test_biosid_independent test_biosid_independent.cpp LIBS neckval_sim neckval_io neckval_truth)
# Issue 15: VDT L7's independent truth (hand-derived torso-neck-head equations, own RK4) against Simbody, its energy balance and the catalog (a few seconds).
neckval_add_test(test_vdt_independent test_vdt_independent.cpp LIBS neckval_sim neckval_io neckval_truth_trial)
# Issue 15: VDT B9's independent truth (Lagrange's equations by hand, a 3/8-rule RK4) against Simbody, its world-frame energy balance and the catalog (a few seconds).
neckval_add_test(test_vdt_b9_independent test_vdt_b9_independent.cpp LIBS neckval_sim neckval_io neckval_truth_trial)
# seed 002's 10-body model on the NBDL frontal case (joint load by hand, energy balance).
neckval_add_test(test_dejager_energy test_dejager_energy.cpp LIBS neckval_sim neckval_io)
neckval_add_test(test_energy_models test_energy_models.cpp LIBS neckval_io neckval_model)
# The base_rotation effect's prescribed pitch against its closed form.
neckval_add_test(test_base_rotation test_base_rotation.cpp LIBS neckval_diagnose neckval_io)
# Every case's declared accuracy against a 1e-9 solution (about 15 s), and the output spline.
neckval_add_test(test_declared_accuracy test_declared_accuracy.cpp LIBS neckval_sim neckval_io)
# Active muscles (activation step response) and the gravity equilibrium (residual, hold).
neckval_add_test(test_active_equilibrium test_active_equilibrium.cpp LIBS neckval_sim neckval_io)
# Issue 20 part 2: the rosenbrock-w integrator against RK-Merson's 1e-9 solution on NBDL 15 g.
neckval_add_test(test_rosenbrock test_rosenbrock.cpp LIBS neckval_sim neckval_io)
# Issue 15: NBDL frontal's independent truth (sagittal absolute-coordinate de Jager model, own RK4) against Simbody, its energy balance and the catalog.
neckval_add_test(test_nbdl_independent test_nbdl_independent.cpp LIBS neckval_sim neckval_io neckval_truth_trial)
