# SimArm and SimHaptic, the simulated devices behind the HAL.
foreach(t arm haptic)
  bimanual_add_test(test_sim_${t} SOURCES sim_${t}_test.cpp LIBS bimanual_sim_devices LABELS sim)
endforeach()
