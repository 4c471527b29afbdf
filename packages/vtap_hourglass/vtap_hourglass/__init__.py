"""vtap_hourglass: hourglass flow with the vtap engine, no ROS.

    runner.run_hourglass(scenario)      fill the upper bulb (pour + settle on a plate), open, record the counting
                                        plane, detect clogs, optionally turn the glass over (rotating gravity)
    outputs.write_run(run, dir)         records.csv, flow_rate.csv, flow.png, summary.yaml
    series.run_series(scenario, seeds)  every orifice of the sweep x every seed; runs.csv, clogging.csv
    checks.*                            Beverloo C and k, steady flow, clogging transition (CheckResult each)

Scenarios: scenarios/hourglass/*.yaml (vtap_scenario.load_hourglass); command: `vtap hourglass`; docs/hourglass.md.
"""
