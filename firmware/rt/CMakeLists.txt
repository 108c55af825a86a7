# bimanual_firmware_rt: real-time setup of the loop thread (memory lock, SCHED_FIFO, CPU) and its clock.
bimanual_module(bimanual_firmware_rt SOURCES src/rt_setup.cpp PUBLIC bimanual_hal Threads::Threads)
