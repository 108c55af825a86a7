# bimanual_campaign on 20 variants of box translation, with and without SEIKO (80 s on 2 cores):
# the tool works end to end; the 1000-variant figures are a measurement (docs/campaign.md).
add_test(NAME test_bimanual_campaign
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.py
          ${PROJECT_BINARY_DIR}/host_tools/bimanual_campaign
          ${PROJECT_SOURCE_DIR}/config/scenarios/box_translation.yaml)
set_tests_properties(test_bimanual_campaign PROPERTIES LABELS "scenario" TIMEOUT 900)
