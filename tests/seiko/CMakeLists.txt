# Task-Space SEIKO tests (issue 3): contact wrench cone rows, matrices vs finite differences, the
# paper's experiments at the optimiser level, infeasible targets, allocations.
bimanual_add_test(test_seiko_cwc SOURCES contact_wrench_cone_test.cpp
  LIBS bimanual_control LABELS seiko)
foreach(part matrices experiments robustness alloc explore)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/seiko_${part}_test.cpp)
    bimanual_add_test(test_seiko_${part} SOURCES seiko_${part}_test.cpp
      LIBS bimanual_control bimanual_urdf LABELS seiko)
  endif()
endforeach()
