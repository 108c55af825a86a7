# The grasped-box tests share seiko_fixture.hpp, whose grasp is the firmware's
# (firmware::graspConfiguration in bimanual_firmware_run): the world's convention, one copy.
bimanual_add_test(test_contact_wrench_cone SOURCES contact_wrench_cone_test.cpp
  LIBS bimanual_control_seiko LABELS seiko)
foreach(t grasp_check seiko_alloc seiko_torque_margin seiko_experiments seiko_matrices seiko_robustness
    seiko_soft_fallback seiko_sqp_budget)
  bimanual_add_test(test_${t} SOURCES ${t}_test.cpp
    LIBS bimanual_control_seiko bimanual_control_urdf bimanual_firmware_run LABELS seiko)
endforeach()
target_link_libraries(test_seiko_experiments PRIVATE bimanual_host_qp_file)
