bimanual_add_test(test_remote_haptic SOURCES remote_haptic_test.cpp LIBS bimanual_firmware_remote)

# A cut of the link between the station and the robot while the object is held: two network
# namespaces joined by a veth pair (the test makes them; root), the link down for 3 s.
add_test(NAME remote_link_partition
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/link_partition.py
          --fw $<TARGET_FILE:bimanual_fw> --console $<TARGET_FILE:bimanual_console>
          --record $<TARGET_FILE:bimanual_record>
          --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/box_translation.yaml)
# The firmware in real time: alone (beside other tests it misses deadlines on two cores).
set_tests_properties(remote_link_partition PROPERTIES LABELS "firmware;dds;remote" TIMEOUT 120
  RUN_SERIAL TRUE)

# Delay and loss on that link (tc netem), the force feedback in the loop through the scripted
# station's simulated handles: the station in a user-mode Linux guest, whose kernel has sch_netem
# (this project's dev and CI kernels do not), on a tap device in a namespace the test makes, the
# robot on the host. Not in a sanitizer build (ASan does not run in the guest, tests/hil).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=(address|memory|thread)")
  add_test(NAME remote_link_netem
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/link_netem.py
            --fw $<TARGET_FILE:bimanual_fw> --station $<TARGET_FILE:bimanual_station>
            --config ${PROJECT_SOURCE_DIR}/config --runner ${PROJECT_SOURCE_DIR}/tests/hil/run_in_uml.sh)
  # Serial: it pins the loop to CPU 1 and the guest to CPU 0.
  set_tests_properties(remote_link_netem PROPERTIES
    LABELS "firmware;dds;remote;hil" TIMEOUT 600 RUN_SERIAL TRUE)
endif()
