# The paper's third experiment (§IV, the stack-of-books figure): a stack of objects moved by physical interaction.
# Three books (0.2 x 0.08 x 0.2 m; 1.2, 1.0 and 0.8 kg) stand side by side, squeezed between the
# pads as between two hands. The remote operator lifts them, then holds the clutch; a local
# operator pushes the stack 10 cm along +x, and the admittance (eqs. 9-10) turns the estimated
# external wrench into the object target. The controller's model is off: it believes it holds
# 3.6 kg (+20%) with the CoM 2 cm ahead of, 2 cm above and 1 cm to the left of the true one, and
# the simulated arms' masses, inertias and CoMs are perturbed by up to ±20% (model_mismatch).
# The admittance/impedance trade-off is the admittance spring K_d (eq. 10) towards the remote
# operator's frozen command: stack_push.yaml (20 N/m), stack_push_admittance.yaml (20 N/m:
# follows the push, but the +20% mass error drifts the target up), stack_push_impedance.yaml
# (2000 N/m: no drift, but the push hardly moves the stack). This file: the admittance end.
name: stack_push_admittance
duration_s: 10.0
seed: 1
system: ../bimanual.yaml
object:                        # the leftmost book, against the left pad
  size: [0.20, 0.08, 0.20]     # m
  mass: 1.2                    # kg
  mu: 0.8                      # true pad-book and book-book friction (simulation)
  position: [0.45, -0.22, 0.35]  # m, centre at start, W
  table: true
stack:                         # the next books, towards the right pad
  - {size: [0.20, 0.08, 0.20], mass: 1.0}
  - {size: [0.20, 0.08, 0.20], mass: 0.8}
object_model: {mass: 3.6, com_offset: [0.02, -0.06, 0.02]}  # m from object.position; true: [0, -0.069, 0]
model_mismatch: true
mismatch_fraction: 0.2
start_grasped: true
planning_mu: 0.4
min_normal_force: 5.0
seiko:
  contact: {half_x: 0.01, half_y: 0.01}  # m: SEIKO keeps the centre of pressure well inside the pad
admittance: true
admittance_params:             # [angular; linear]
  stiffness: [10, 10, 10, 20, 20, 20]    # N*m/rad, N/m
  damping: [4, 4, 4, 40, 40, 40]         # N*m*s/rad, N*s/m
remote_operator: stack_push.op
local_operator: stack_push.local
commands:                      # the operator station: enable the arms, then grasp
  - {t: 0.010, mode: teleop}
  - {t: 0.020, mode: bimanual}
