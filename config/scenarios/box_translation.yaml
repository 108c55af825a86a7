# The paper's first experiment (§IV, Fig. 5a): the box is moved along +x with both shoulder
# (joint 2) torque limits lowered, until the arms cannot hold it further.
# Limit ratio: the paper uses 0.9. On this model a box the Panda's 12 N*m wrists can hold
# (4 kg here) never loads the shoulders to 0.9 * 87 N*m before the arms run out of reach
# (x ~ 0.8 m; SEIKO's own optimiser-level test finds the same with 5 kg), so the scenario uses
# 0.75 to make the limit bind inside the workspace.
# With SEIKO the box follows, then stops where the limit binds, and is held; with --no-seiko the
# same command drives the shoulders into their limit and the box slips or falls.
name: box_translation
duration_s: 14.0
seed: 1
system: ../bimanual.yaml
object:
  size: [0.20, 0.25, 0.20]     # m; y = distance between the pads
  mass: 4.0                    # kg
  com_offset: [0.0, 0.0, 0.0]  # m from the geometric centre
  mu: 0.8                      # true pad friction (rubber pads, simulation)
  position: [0.45, -0.30, 0.35]  # m, centre at start, W (midway between the arms)
  table: true
start_grasped: true            # the pads start on the box's faces
planning_mu: 0.4               # SEIKO plans with less friction than there is: a margin
min_normal_force: 5.0          # N
seiko:
  contact: {half_x: 0.01, half_y: 0.01}  # m: SEIKO keeps the centre of pressure well inside the pad
  torque_limit_ratio: [1.0, 0.75, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.75, 1.0, 1.0, 1.0, 1.0, 1.0]
remote_operator: box_translation.op
commands:                      # the operator station: enable the arms, then grasp
  - {t: 0.010, mode: teleop}
  - {t: 0.020, mode: bimanual}
