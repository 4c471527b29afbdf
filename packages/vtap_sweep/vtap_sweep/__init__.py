"""vtap_sweep: experiment sweeps over a base scenario on Dask distributed (`vtap sweep`, docs/sweeps.md).

    sweep_file   the sweep file: base, parameters (values / grid / random / simplex), seeds, set, full
    points       its points (changes x seeds) and their stable ids
    point_run    one point, headless, in a worker process: result.json written last
    execution    the points on a LocalCluster or an existing scheduler; resume, retries, progress
    results_table / aggregate / plots   the tidy table, the figures over seeds per setting, the plots
"""
