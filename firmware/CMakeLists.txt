# firmware: filled in by the issues that build it.
