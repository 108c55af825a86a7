# The paper's first experiment (§IV, Fig. 5a) with the Panda as it ships with its Franka Hand:
# robots/panda_hand/panda_hand.urdf is a tree (the hand's two fingers are a side branch), the
# fingers are closed on the pad's stem (held at 0 m and lumped into link 7: docs/robots.md) and
# the pad sits 0.12 m beyond the flange, 7 cm further out than robots/panda/panda.urdf's.
# Everything else is box_translation.yaml's: the box pushed along +x with both shoulder torque
# limits lowered to 0.75, until the arms cannot hold it further; with SEIKO it stops and is held.
name: box_translation_hand
duration_s: 14.0
seed: 1
system: ../bimanual.yaml
robot:
  urdf: ../../robots/panda_hand/panda_hand.urdf
  base_link: panda_link0
  hand_frame: panda_pad_contact
  lumped_joints: {panda_finger_joint1: 0.0}   # m: closed on the pad's stem
object:
  size: [0.20, 0.25, 0.20]
  mass: 4.0
  com_offset: [0.0, 0.0, 0.0]
  mu: 0.8
  position: [0.45, -0.30, 0.35]
  table: true
start_grasped: true
planning_mu: 0.4
min_normal_force: 5.0
seiko:
  contact: {half_x: 0.01, half_y: 0.01}
  torque_limit_ratio: [1.0, 0.75, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.75, 1.0, 1.0, 1.0, 1.0, 1.0]
remote_operator: box_translation.op
commands:
  - {t: 0.010, mode: teleop}
  - {t: 0.020, mode: bimanual}
