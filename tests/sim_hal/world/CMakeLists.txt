# The ODE world: gravity, dynamics against the model, grasp physics, scripts, stacks (the socket
# test, which builds its world through the sim backend, is in tests/firmware/run; SimArm and
# SimHaptic are in tests/sim_hal/devices). The grasp test drives the arms through SimArm
# (arm_grasp_util.hpp).
foreach(t world scripts stack)
  bimanual_add_test(test_sim_${t} SOURCES ${t}_test.cpp LIBS bimanual_sim_world LABELS sim)
endforeach()
bimanual_add_test(test_sim_grasp SOURCES grasp_test.cpp LIBS bimanual_sim_devices LABELS sim)
