# Issue 8, scenario 5: connector insertion. A connector (a 1 kg housing, 10 x 16 x 10 cm, with a
# pin under it: 20 mm across, 50 mm long, a hemispherical nose) stands on its pin on a stand
# 6 cm behind a socket, between the pads. The socket is a 30 mm deep hole of radius 10.5 mm: 1 mm
# diametral clearance (0.5 mm radial) at the 12-sided hole's flats, its tightest spot. The remote
# operator, in bimanual twist mode, lifts the connector off the stand, carries it over the socket
# and lowers it in; whatever the operator's and the arms' lateral error at the mouth (a few mm),
# the pin's rounded nose is the lead-in that slides it into the hole and the hands' impedance
# yields. Full depth: the tip on the hole's bottom, i.e. the housing's centre 10 cm above it.
name: insertion
duration_s: 15.0
seed: 1
system: ../bimanual.yaml
object:                          # the connector's housing, between the pads
  size: [0.10, 0.16, 0.10]       # m; y is the distance between the pads
  mass: 1.0                      # kg, housing and pin (the pin is geometry only)
  mu: 0.6                        # true pad-housing friction
  position: [0.39, -0.302, 0.291]  # m, centre at start, W: its pin 1 mm above the stand
  table: false                   # the stand carries it
  pin: {radius: 0.010, length: 0.050}  # m, under the housing
fixtures:                        # the stand, 2 cm clear of the socket's block; its top at z = 0.19
  - {size: [0.04, 0.04, 0.02], position: [0.39, -0.302, 0.18], mu: 0.3}
socket:                          # the hole's bottom centre, W (the mouth at z = 0.18)
  position: [0.45, -0.30, 0.15]
  radius: 0.0105                 # m, inscribed: 0.5 mm radial clearance
  depth: 0.030                   # m
  wall: 0.010                    # m
  sides: 12
  mu: 0.2                        # pin-socket friction
goal:                            # full depth: the tip on the bottom, the pin on the hole's axis
  position: [0.45, -0.30, 0.25]
  tolerance: 0.0015
start_grasped: true
min_normal_force: 5.0            # N per pad (SEIKO plans with 0.8 x the true mu: a margin)
seiko:
  contact: {half_x: 0.01, half_y: 0.01, f_max: 80.0}  # m, m, N: a connector's housing, not a brick
remote_operator: insertion.op
commands:                        # the operator station: enable the arms, then grasp
  - {t: 0.010, mode: teleop}
  - {t: 0.020, mode: bimanual}
