# The paper's second torque-limit experiment (§IV, Figs. 5b and 6): the remote operator rotates
# the box about the world x axis; its centre of mass sits 6 cm above the centre of the hands, so
# the rotation moves the CoM towards the lower (right) hand and loads that arm more.
# Limit ratio 0.75 on both shoulders (the paper: 0.9), as in box_translation.yaml and for the same
# reason: on this model a box the 12 N*m wrists can hold does not load the shoulders to 0.9 of
# 87 N*m inside the workspace. The box is held 0.73 m ahead, where both shoulders carry ~0.85 of
# their configured limit before the rotation starts.
# With SEIKO: the box follows the rotation until the right shoulder reaches its limit (~4 s), then
# the adapted rotation falls behind the command (up to ~7 degrees); the box is held. Without SEIKO
# (--no-seiko): the right shoulder runs past its configured limit into the actuator limit, the arm
# sags into a joint limit and the box falls.
name: box_rotation
duration_s: 16.0
seed: 1
system: ../bimanual.yaml
object:
  size: [0.20, 0.25, 0.20]     # m; y = distance between the pads
  mass: 4.0                    # kg
  com_offset: [0.0, 0.0, 0.06] # m from the geometric centre: above the hands' centre line
  mu: 0.8                      # true pad friction (rubber pads, simulation)
  position: [0.73, -0.30, 0.35]  # m, centre at start, W (midway between the arms)
  table: true
start_grasped: true            # the pads start on the box's faces
planning_mu: 0.4               # SEIKO plans with less friction than there is: a margin
min_normal_force: 5.0          # N
seiko:
  contact: {half_x: 0.01, half_y: 0.01}  # m: SEIKO keeps the centre of pressure well inside the pad
  torque_limit_ratio: [1.0, 0.75, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.75, 1.0, 1.0, 1.0, 1.0, 1.0]
remote_operator: box_rotation.op
commands:                      # the operator station: enable the arms, then grasp
  - {t: 0.010, mode: teleop}
  - {t: 0.020, mode: bimanual}
