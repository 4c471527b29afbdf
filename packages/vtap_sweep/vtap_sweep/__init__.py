"""vtap_sweep: experiment sweeps over a base scenario (issue 8). Work in progress: the sweep file and its points."""
