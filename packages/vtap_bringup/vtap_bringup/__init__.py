"""The vtap command line and the tools that start and supervise the node set."""
