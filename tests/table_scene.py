"""The table scene of thesis 4.4 (config/scenario_table.yaml, HAND_ON_TABLE): the constants of the
closed-loop test (tests/core/control/test_sim_loop.py) and of its DDS version
(tests/graph/test_control_node_table.py)."""

# numbers from tools/com_shift_feasibility.py
COM_SHIFT_X = 0.30          # m, thesis 4.4: "the CoM position is moved 0.3 m forward"
# m, commanded CoM rise during the shift: the shoulder passes over the palm, so the shoulder-palm
# distance shrinks unless the body rises with it.  Under this load the CoM settles ~7 mm below a
# commanded height (soft DCM z task), so 0.14 m raises it ~0.133 m, which ends the arm nearly
# straight (elbow about -0.3 rad) under the shoulder; the tool's static check at 0.13 m puts every
# joint torque within its limit.  (0.13 m commanded ends the elbow at -0.47 rad, held at its
# 40 N m limit.)
COM_RISE = 0.14
# N, limits.hand_max_force (sum of rho) for this scene instead of the default 150 N: the moment
# about the toe line at the end, vertical palm force, needs 77 kg * 9.81 m/s^2 * 0.202 m / 0.52 m
# = 293 N with the foot CoP on the toe line and 311 N with it 0.02 m inside the soles (CoM x
# 0.342 m, palm 0.66 m, toes 0.14 m); sum(rho) = F_z sqrt(1 + mu^2) = 317 N for that.  320 N gives
# that, and a larger cap only lets the controller's minimum-norm force split put more than the
# need on the palm, which loads the elbow (its end torque: 88% of the limit at 320 N, 92% at 330 N).
TABLE_HAND_MAX_FORCE = 320.0
MU_HAND = 0.2               # the controller's default palm mu (config/momentum_controller.yaml)
