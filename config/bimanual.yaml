# System configuration of the bimanual controller (bimanual_fw). Units SI, angles in rad.
# Paths are relative to this file's folder unless absolute. The other parts of the configuration
# live in their own files, named here: each parameter has exactly one source of truth.
robot:
  urdf: ../robots/panda/panda.urdf
  base_link: panda_link0
  hand_frame: panda_pad_contact      # the paper's L / R frames: pad surface centre, z into the object
  # Bases as in the paper: two arms side by side facing the same way (+x), the world frame W at
  # the left arm's base; the right arm stands `right_base.position` away (to the left arm's right).
  left_base: {position: [0.0, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}
  right_base: {position: [0.0, -0.6, 0.0], rpy: [0.0, 0.0, 0.0]}
  gravity: [0.0, 0.0, -9.81]         # m/s^2, in W

loop:
  period_s: 0.001                    # the control period; SEIKO's dt follows it
  lock_memory: true                  # mlockall; a warning (not a failure) when not permitted
  fifo_priority: 80                  # SCHED_FIFO priority of the loop thread; 0 = do not change
  cpu: -1                            # pin the loop thread to this CPU; -1 = no pinning

safety:
  stale_cycles: 3                    # cycles without a fresh arm/haptic state -> fault
  seiko_failure_cycles: 20           # consecutive SEIKO failures -> fault
  overrun_cycles: 5                  # consecutive missed deadlines -> fault
  joint_position_margin: 0.02        # rad beyond the URDF limit -> fault
  joint_velocity_ratio: 1.2          # |dq| above this times dq_max -> fault
  hold_damping: [20, 20, 20, 20, 4, 4, 2]  # N*m*s/rad, the damped hold after a fault

parts:
  seiko: seiko.yaml                  # Task-Space SEIKO weights, limits, object defaults
  fic: fic.yaml                      # interaction controller (the paper's Table I)
  operator: operator.yaml            # remote operator: Sigma.7 mapping (eq. 6) and force feedback
  sim: sim.yaml                      # the ODE simulation (plant) for --backend sim
  dds: cyclonedds-loopback.xml       # DDS stays on 127.0.0.1 without multicast unless overridden

# DDS Security (docs/security.md): a site's folder made by toolchain/security.sh. Empty: unsecured,
# the loopback default for laptops and tests. Each program takes its identity's subfolder
# (bimanual_fw: controller; bimanual_console and bimanual_teleop: station; bimanual_record:
# observer; --identity NAME for another); the host tools read this with --system FILE.
security:
  directory: ""
