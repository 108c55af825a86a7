# sim_hal: filled in by the issues that build it.
