# latency: bimanual_latency (the loop's PeriodicClock and RT setup) side by side with cyclictest.
# A short run that asserts only that both tools produced numbers: timing is never asserted here
# (the machine may be a noisy VM). Needs the right to SCHED_FIFO 80 (root or an rtprio limit):
# cyclictest refuses to run without it, and the test then fails rather than skip. For figures
# run the script by hand, e.g.
#   tests/latency/compare_cyclictest.sh --tool build/dev/host_tools/bimanual_latency --duration 30
add_test(NAME latency_compare_cyclictest
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compare_cyclictest.sh
    --tool $<TARGET_FILE:bimanual_latency> --duration 2 --check)
set_tests_properties(latency_compare_cyclictest PROPERTIES LABELS latency TIMEOUT 60 RUN_SERIAL ON)
