# Interaction controller gains: paper Table I (Collaborative bimanual manipulation, §III-D).
# Must agree with bimanual::fic::FicParams defaults
# (control/fic/include/bimanual/control/fic/fic_params.hpp).
# Each law: f = saturation force (N, or N*m for angular/joint), d = error where it saturates
# (m; angles in degrees, keys *_deg), zeta = damping factor (k_p = f/d, k_d = 2 zeta sqrt(k_p)).
fic:
  xi: 0.9                 # NLPD: fraction of d where the tanh saturation starts (eq. 13)
  cartesian:              # NLPD per hand, eq. 13 (E_max = f)
    linear:  { f: 20.0, d: 0.08, zeta: 0.8 }    # f: Table I gives 10-40 N; 20 N default
    angular: { f: 2.0, d_deg: 8.0, zeta: 0.2 }  # f in N*m
  relative:               # PD on the pose of the right hand in the left hand frame, eq. 12
    linear:  { f: 50.0, d: 0.05, zeta: 0.4 }
    angular: { f: 5.0, d_deg: 5.0, zeta: 0.1 }  # Table I prints N; it is N*m
  joint:   { f: 0.3, d_deg: 10.0, zeta: 0.0 }   # PD per joint, eq. 12, f in N*m
  limits:
    dtau_max: 1000.0      # N*m/s, FCI torque-rate limit (1 N*m per 1 ms cycle)
# Not here, each has one source: the per-joint torque limit ratios (seiko.yaml, they bound both
# SEIKO and the commands), whether gravity is compensated (a property each HAL backend declares),
# the hand frame (bimanual.yaml, robot.hand_frame).
