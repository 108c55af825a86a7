# host_tools: filled in by the issues that build it.
