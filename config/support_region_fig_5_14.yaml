# A contacts file for `escher support-region --contacts` (format: escher_core/support/spec.py):
# the thesis's Fig. 5.14 b stance on ESCHER's geometry (escher_core/support/cases.py): both soles
# side by side, toes on x = 0, the left palm pad on a wall at (0.4, 0.4, 1.2) m whose normal is -y
# (rpy roll pi/2: frame z = -y, x = x, y = z), mu 0.5, 150 N normal-force limit; feet mu 0.8 (the
# controller's).
mass: 77.0
contacts:
- name: left_foot
  position: [-0.11, 0.1, 0.0]
  rpy: [0.0, 0.0, 0.0]
  half_extents: [0.11, 0.06]
  mu: 0.8
  max_normal_force: null
- name: right_foot
  position: [-0.11, -0.1, 0.0]
  rpy: [0.0, 0.0, 0.0]
  half_extents: [0.11, 0.06]
  mu: 0.8
  max_normal_force: null
- name: left_hand
  position: [0.4, 0.4, 1.2]
  rpy: [1.5707963, 0.0, 0.0]
  half_extents: [0.04, 0.04]
  mu: 0.5
  max_normal_force: 150.0
