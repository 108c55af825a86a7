# sim_hal: the simulated plant (ODE) and the HAL backends on it.
add_subdirectory(world)    # the ODE world, the simulated Sigma.7s and operators: bimanual_sim_world
add_subdirectory(devices)  # SimArm / SimHaptic, the HAL interfaces on the world: bimanual_sim_devices
