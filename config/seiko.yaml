# Task-Space SEIKO defaults (control/seiko/include/bimanual/control/seiko/seiko_config.hpp,
# SeikoConfig), read by firmware/config/src/system_config.cpp (readSeikoConfig; unknown keys are
# rejected; the QP itself: docs/seiko.md). Values from the paper / the authors' implementation.
# Units SI. dt is not here: it is the control loop period.
# The problem variants (torque_limits, object_equilibrium, torque_cost) are not configuration:
# bimanual_fw --no-seiko switches them off for the paper's comparison.
seiko:
  weights:
    dq_regularisation_rate: 10000.0   # 1/s; the weight on Δq [rad] is rate * dt (10 at 1 kHz)
    dlambda_regularisation: 10.0      # on Δλ [N, N*m]
    posture: 2.5                      # on the joint posture error [rad]
    hand_orientation: 100.0           # on the hand orientation error [rad]
    hand_position: 1000.0             # on the hand position error [m]
    torque: 1.0e-4                    # on the linearised static joint torque [N*m]
    wrench_target: 1.0                # on the hand wrench target error [N, N*m]
    torque_excess: 1.0                # on a torque beyond its limit [N*m] (pulls it back)
    contact_excess: 0.01              # soft fallback: on a contact row beyond its bound [N, N*m]
  posture_error_clamp: 0.1       # rad, per joint
  orientation_error_clamp: 0.01  # rad, norm of a hand orientation error
  position_error_clamp: 0.01     # m, norm of a hand position error
  # |tau_i| <= ratio_i * tau_max_i, left joints 1-7 then right joints 1-7 (paper: 0.9 on joint 2)
  # These bound SEIKO's plan; the commands are clamped at the actuators' limits (tau_max).
  torque_limit_ratio: [1.0, 0.9, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.9, 1.0, 1.0, 1.0, 1.0, 1.0]
  adaptive_joint_bounds: true    # a joint outside its range never makes the QP infeasible
  adaptive_torque_bounds: true   # likewise for a torque outside its limit
  # The fraction of each configured limit the plan keeps for the controller's feedback terms,
  # which the joints deliver on top of it (docs/seiko.md, "The torque the joints deliver").
  torque_margin: 0.01
  # SQP iterations per control cycle: up to max_iterations, fewer when a step is within both
  # tolerances or the time budget (s) is spent. The joint velocity rows bound the whole cycle's
  # motion. One a cycle, as the paper: more converge the plan but take the delivered torque
  # further past its configured limit (docs/seiko.md, "Iterations per cycle").
  sqp:
    max_iterations: 1
    time_budget: 0.0004          # s; 0 = no time cap
    joint_tolerance: 1.0e-6      # rad, |Δq|_inf of one iteration
    wrench_tolerance: 1.0e-2     # N and N*m, |Δλ|_inf of one iteration
  warm_start: true               # QP warm start from the previous active set
  active_tolerance: 1.0e-7       # diagnostic only
  closure_error_clamp: 1.0e-3    # m and rad per step: the kinematic closure's correction bound
  equilibrium_projection: true   # make the object equilibrium exact after each step (not in the paper)
  # Bimanual mode: an infeasible QP is solved again with the contact families and the configured
  # torque limits widened by the grasp check's slacks (never the actuators' limits), so the object
  # stays held and the plan moves back (docs/seiko.md, "Degrading gracefully").
  soft_fallback: true
  object_mass: 3.0               # kg
  contact:                       # both pads (rectangular contact wrench cone)
    mu: 0.4                      # friction coefficient
    half_x: 0.05                 # m, pad half-size along the hand x axis
    half_y: 0.05                 # m, pad half-size along the hand y axis
    f_min: 5.0                   # N, minimum normal force: a pad is never planned unloaded
    f_max: 150.0                 # N, maximum normal force: what an arm's squeeze can deliver
    friction_margin: 0.0         # the friction and torsion rows plan with mu * (1 - this)
    cop_margin: 0.0              # the CoP and torsion rows plan with the half sizes * (1 - this)
