foreach(t contact_wrench_cone seiko_alloc seiko_experiments seiko_matrices seiko_robustness)
  bimanual_add_test(test_${t} SOURCES ${t}_test.cpp LIBS bimanual_control_seiko bimanual_control_urdf LABELS seiko)
endforeach()
target_link_libraries(test_seiko_experiments PRIVATE bimanual_host_qp_file)
