# Simulation parameters (sim_hal; SimConfig in
# sim_hal/world/include/bimanual/sim_hal/world/config.hpp, read by firmware/config's sim_config.hpp).
# Every key is optional (defaults shown); unknown keys and out-of-range values are errors naming
# the file, line and key. Relative paths are relative to this file's folder.
# A scenario run (bimanual_fw --backend sim) builds its simulation from this file, then takes
#  - from the system configuration (bimanual.yaml), their one source: urdf, hand_frame,
#    arm_spacing, gravity and dt (below, commented out); set here, they serve a world built from
#    this file alone, and a run warns (also in the summary's warnings) when one differs;
#  - from the scenario (docs/scenarios.md, "The simulation"): seed, box, table.enabled and
#    table.top_centre, mismatch, remote_script, local_script, and q_init when the arms start at
#    the object (box.enabled and box.yaw are always true and 0: a warning when set otherwise).
# Everything else here is what a run simulates.
# Settings measured to hold and slip as physics says: docs/sim_scripts.md, "World" (ODE 0.16; the
# parameters' meaning: the ODE manual, http://ode.org/wiki/index.php/Manual).
sim:
  # urdf: ../robots/panda/panda.urdf   # a run: robot.urdf, the URDF of the controller's model
  # hand_frame: panda_pad_contact      # a run: robot.hand_frame (F_ext_hand is expressed here)
  # The arms' bodies are the model's (robot.base_link, robot.lumped_joints). A body whose inertia
  # violates the triangle inequality (no rigid body has it) is refused: as_described; or replaced
  # by the nearest consistent inertia: nearest_consistent (docs/robots.md).
  arm_inertia: as_described
  # arm_spacing: 0.6                   # m, right base at (0, -spacing, 0); a run: robot.right_base
  # gravity: [0.0, 0.0, -9.81]         # a run: robot.gravity
  # dt: 0.001                          # s, one dWorldStep; a run: loop.period_s (one per cycle)
  seed: 1                            # noise and model mismatch (a run: the scenario's)
  pad_mode: arms                     # arms | free_pads (physics tests without arms)
  pad_size: [0.10, 0.10, 0.01]       # m, as the URDF's pad collision box
  arms:
    left:
      compensates_gravity: true      # FCI-like: the sim adds the nominal model's G(q)
      q_init: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]
      noise: {q: 0.0, dq: 0.0, tau: 0.0, force: 0.0, torque: 0.0}
    right:
      compensates_gravity: true
      q_init: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]
      noise: {q: 0.0, dq: 0.0, tau: 0.0, force: 0.0, torque: 0.0}
  plant:
    armature: [0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01]   # kg*m^2, plant = M(q) + diag(a)
    viscous: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]           # N*m*s/rad
    coulomb: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]           # N*m (tanh-smoothed)
  # direct = dWorldStep (exact, the default); quick = dWorldQuickStep with `iterations` (faster,
  # iterative: use with the contact spring soft_erp 0.091, soft_cfm 9.1e-4; see docs/sim_scripts.md)
  stepper: {method: direct, iterations: 40}
  contact: {soft_erp: 0.2, soft_cfm: 1.0e-5, max_contacts_per_pair: 4}
  box:                               # a run: the scenario's object
    enabled: true
    size: [0.2, 0.2, 0.2]            # m
    mass: 3.0                        # kg
    com_offset: [0.0, 0.0, 0.0]      # m, CoM relative to the geometric centre, box axes
    mu: 0.5                          # pad-box friction coefficient
    position: [0.5, -0.3, 0.301]     # m, geometric centre (1 mm above the table top)
    yaw: 0.0
  table: {enabled: true, size: [0.6, 0.6, 0.02], top_centre: [0.5, -0.3, 0.2], mu: 0.3}
  floor: true
  mismatch: {enabled: false, mass_fraction: 0.2, com_fraction: 0.2}
  haptic:
    mass: 0.3                        # kg, handle
    damping: 2.0                     # N*s/m
    hand_stiffness: 300.0            # N/m, operator's hand spring
    hand_damping: 6.0                # N*s/m
    command_delay: 0.0               # s, device state -> controller (a network), <= 250 dt
    feedback_delay: 0.0              # s, controller's force -> device
    limits: {max_force: 12.0, max_torque: 0.2, max_gripper_force: 8.0, workspace_radius: 0.075}
  remote_script: ""                  # e.g. scenarios/box_translation.op
  local_script: ""
