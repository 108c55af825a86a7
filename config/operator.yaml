# The remote operator's two Sigma.7 devices (control/operator/include/bimanual/control/operator/
# operator_interface.hpp, OperatorConfig), read by firmware/config/src/system_config.cpp (unknown
# keys are rejected). Units SI; device axes: x forward, y left, z up (the device base, aligned with W).
operator:
  bimanual_device: 1          # the device that moves the object in bimanual mode: 0 left, 1 right
  devices:                    # eq. 6: pose mode adds the scaled displacement to a reference; twist
    left:                     # mode integrates it (rate * displacement), so the small workspace
      translation: twist      # can move the object anywhere. The clutch button re-indexes.
      rotation: twist
      scale_linear: 1.0       # pose mode, m per m
      scale_angular: 1.0      # pose mode, rad per rad
      rate_linear: 2.0        # twist mode, (m/s) per m of displacement
      rate_angular: 1.0       # twist mode, (rad/s) per rad
      dead_band_linear: 0.001 # twist mode, m: a handle at rest this close to the centre commands
      dead_band_angular: 0.01 # nothing (rad); beyond it the whole displacement counts
    right: {translation: twist, rotation: twist, scale_linear: 1.0, scale_angular: 1.0,
            rate_linear: 2.0, rate_angular: 1.0, dead_band_linear: 0.001, dead_band_angular: 0.01}
  feedback:
    centring_linear: 200.0        # N/m, workspace-centring spring of twist-mode parts
    centring_angular: 0.5         # N*m/rad
    centring_linear_pose: 0.0     # pose-mode parts (a spring would fight the absolute command)
    centring_angular_pose: 0.0
    damping_linear: 5.0           # N*s/m
    damping_angular: 0.01         # N*m*s/rad
    limit_linear: 100.0           # N/m on (SEIKO's adapted pose - the commanded one): feel the limits
    limit_angular: 1.0            # N*m/rad
    max_force: 12.0               # N    (CHAI3D's Sigma.7 software limits; the HAL saturates too)
    max_torque: 0.2               # N*m
    max_gripper: 8.0              # N
    # Devices behind a network: the round trip (s) from a device state to its force reaching the
    # handle. The springs and dampers are scaled so that k_total * T + b <= the budget (the
    # damping of the operator's hand and the device): 50 ms each way without it leaves the
    # handle in a limit cycle (tests/firmware/run/closed_loop_test.cpp). 0 = devices on this computer.
    round_trip_delay: 0.0
    delay_damping_budget_linear: 10.0    # N*s/m
    delay_damping_budget_angular: 0.015  # N*m*s/rad
# Devices reached over DDS (bimanual_fw --haptic dds: the console's handles, a remote Sigma.7),
# firmware/remote/include/bimanual/firmware/remote/remote_haptic.hpp.
remote_devices:
  max_age: 0.1       # s: an older device state is a lost link (hold; re-engage the clutch)
  feedback_every: 5  # loop cycles per force-feedback sample sent back (200 Hz at 1 kHz)
