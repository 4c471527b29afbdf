"""A run's poured bed kept on disk until its record is stored, so that a run stopped during its taps (hours for a
full-size case) resumes from the settled bed instead of pouring again.

The bed is the engine's checkpoint (World.save: a loaded world steps on bit for bit as the saved one would), beside
it what the record needs from the pour (the PourFinished event and the figures taken right after it) and what made
it (scenario normal form, engine build, run code): a bed of other code or of another scenario is not resumed.
"""
from __future__ import annotations

import dataclasses
import json
import pathlib
from typing import Any, Dict, Optional, Tuple

import numpy as np

from vtap_scenario import Scenario
from vtap_validate.provenance import engine_version, run_code_version

WORLD_FILE = "poured.vtap"
POUR_FILE = "pour.json"


def _state_to_json(state: Any) -> Dict[str, Any]:
    return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in dataclasses.asdict(state).items()}


def save(directory: pathlib.Path, scenario: Scenario, exp: Any, poured: Any, figures: Dict[str, float]) -> None:
    """Keep the settled bed of exp (its PourFinished event `poured`, and figures measured right after the pour)."""
    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    exp.world.save(str(directory / WORLD_FILE))
    meta = {"scenario_yaml": scenario.to_yaml(), "engine_version": engine_version(), "run_code": run_code_version(),
            "settled": poured.settled, "message": poured.message, "state": _state_to_json(poured.state),
            "figures": figures}
    partial = directory / (POUR_FILE + ".partial")  # the pour file last and whole: it marks the bed complete
    partial.write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")
    partial.replace(directory / POUR_FILE)


def load(directory: pathlib.Path, scenario: Scenario, threads: int) -> Tuple[Optional[Tuple[Any, Any, Dict]], str]:
    """((experiment on the saved bed, its PourFinished event, the figures), "") if directory holds a complete bed of
    this scenario, engine and run code; else (None, why not)."""
    from vtap_sim.experiment import BedState, Experiment, PourFinished

    directory = pathlib.Path(directory)
    if not (directory / POUR_FILE).is_file() or not (directory / WORLD_FILE).is_file():
        return None, "no poured bed kept"
    meta = json.loads((directory / POUR_FILE).read_text(encoding="utf-8"))
    for what, now in (("scenario_yaml", scenario.to_yaml()), ("engine_version", engine_version()),
                      ("run_code", run_code_version())):
        if meta.get(what) != now:
            return None, f"the kept bed has another {what.replace('_yaml', '')}"
    exp = Experiment.from_checkpoint(scenario, str(directory / WORLD_FILE), threads=threads)
    state = BedState(**{k: (np.asarray(v) if isinstance(v, list) else v) for k, v in meta["state"].items()})
    return (exp, PourFinished(settled=meta["settled"], message=meta["message"], state=state), meta["figures"]), ""
