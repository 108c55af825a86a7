# The paper's fourth experiment (§IV, multi-operator part assembly). Part A (a 1.5 kg box) stands
# on the table; part B (a 10 x 10 x 3 cm block) is fixed 13 cm ahead of it. The arms start open above A.
# The remote operator first drives each hand on its own Sigma.7 (independent, teleop mode) down
# beside A and onto its faces, then the station switches to bimanual mode: the grasp is where the
# hands are. The remote operator lifts A, carries it over B, lowers it near B's top and holds the
# clutch. A local operator then guides the final placement by hand through the admittance (a
# soft K_d, the admittance end of the trade-off): A's centre must end within 5 mm of the mark.
name: assembly
duration_s: 22.0
seed: 1
system: ../bimanual.yaml
object:                          # part A
  size: [0.12, 0.16, 0.10]       # m; y is the distance between the pads
  mass: 1.5                      # kg
  mu: 0.6                        # true pad-part friction
  position: [0.45, -0.30, 0.25]  # m, centre at start, W (the table top 1 mm below)
  table: true
fixtures:                        # part B, on the table top (z = 0.199), narrower than A along y
  - {size: [0.10, 0.10, 0.03], position: [0.58, -0.30, 0.214], mu: 0.4}
goal:                            # A resting centred on B
  position: [0.58, -0.30, 0.279]
  tolerance: 0.005
start_grasped: false
pregrasp: {opening: 0.04, lift: 0.06}  # m: each pad 4 cm off its face, both 6 cm up
min_normal_force: 5.0
admittance: true
admittance_params:               # [angular; linear]: follows a guiding hand, springs lightly back
  stiffness: [10, 10, 10, 20, 20, 20]    # N*m/rad, N/m
  damping: [4, 4, 4, 40, 40, 40]         # N*m*s/rad, N*s/m
remote_operator: assembly.op
local_operator: assembly.local
commands:                        # the operator station
  - {t: 0.010, mode: teleop}     # independent: each Sigma.7 drives its hand
  - {t: 6.500, mode: bimanual}   # grasp: the hands are on A's faces
