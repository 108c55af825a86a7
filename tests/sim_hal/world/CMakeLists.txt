# The ODE world: gravity, dynamics against the model, grasp physics, scripts, stacks (the socket
# test, which builds its world through the sim backend, is in tests/firmware/run).
foreach(t world grasp scripts stack)
  bimanual_add_test(test_sim_${t} SOURCES ${t}_test.cpp
    LIBS bimanual_sim_devices bimanual_sim_world bimanual_control_urdf LABELS sim)
endforeach()
