bimanual_add_test(test_remote_haptic SOURCES remote_haptic_test.cpp LIBS bimanual_firmware_remote)

# A cut of the link between the station and the robot while the object is held: two network
# namespaces joined by a veth pair (the test makes them; root), the link down for 3 s.
add_test(NAME remote_link_partition
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/link_partition.py
          --fw $<TARGET_FILE:bimanual_fw> --console $<TARGET_FILE:bimanual_console>
          --record $<TARGET_FILE:bimanual_record>
          --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/box_translation.yaml)
set_tests_properties(remote_link_partition PROPERTIES LABELS "firmware;dds;remote" TIMEOUT 120)
