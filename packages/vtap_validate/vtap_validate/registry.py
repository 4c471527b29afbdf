"""The registry of validation checks, and where checks from other packages plug in.

A Check names what it validates, which modes run it (quick: scaled scenarios, minutes; full: full-size ones,
hours), and a function that runs its scenarios through the RunCache, compares the figures (vtap_validate.comparison)
and writes its plot. `vtap validate` runs every check of the mode, prints each comparison and exits non-zero when
one fails.

Plug-in point: a package that brings its own physics (the hourglass workflow, package vtap_hourglass) adds checks
by exposing `validation_checks() -> list[Check]` in a module listed in PLUGIN_MODULES; the registry imports it
when it is installed and says so when it is not. Its checks then run, print and plot like the built-in ones.
"""
from __future__ import annotations

import importlib
import pathlib
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Sequence, Tuple

from vtap_validate.comparison import Comparison
from vtap_validate.run_cache import RunCache

QUICK, FULL = "quick", "full"
# module paths that may provide validation_checks(); the hourglass helper's package plugs in here
PLUGIN_MODULES: Tuple[str, ...] = ("vtap_hourglass.validation",)


@dataclass
class Context:
    """What a check gets: the mode, the run cache, the repository's scenarios and the output directory."""

    mode: str
    cache: RunCache
    scenarios_dir: pathlib.Path
    out_dir: pathlib.Path

    def scenario(self, name: str):
        import vtap_scenario

        return vtap_scenario.load_file(self.scenarios_dir / f"{name}.yaml")


@dataclass
class Outcome:
    """A check's result: its comparisons (all must pass), tables for the docs, plots written, notes."""

    comparisons: List[Comparison] = field(default_factory=list)
    tables: List[Tuple[str, Sequence[str], List[Sequence[str]]]] = field(default_factory=list)  # title, header, rows
    plots: List[pathlib.Path] = field(default_factory=list)
    notes: List[str] = field(default_factory=list)
    error: str = ""

    @property
    def passed(self) -> bool:
        return not self.error and all(c.passed for c in self.comparisons)


@dataclass(frozen=True)
class Check:
    name: str
    title: str
    modes: Tuple[str, ...]
    run: Callable[[Context], Outcome]
    description: str = ""
    informational_modes: Tuple[str, ...] = ()  # modes in which its outcome is shown but does not decide the exit

    def decides(self, mode: str) -> bool:
        return mode not in self.informational_modes


def builtin_checks() -> List[Check]:
    from vtap_validate.checks import (blends, compaction_law, flowability, random_close_packing, table_3_1,
                                      wall_effect)

    return [wall_effect.CHECK, random_close_packing.CHECK, compaction_law.CHECK, flowability.CHECK, table_3_1.CHECK,
            blends.CHECK]


def plugin_checks() -> Tuple[List[Check], List[str]]:
    """Checks of the installed plug-in packages, and a note per plug-in that is not installed."""
    checks: List[Check] = []
    notes: List[str] = []
    for module_name in PLUGIN_MODULES:
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name and module_name.startswith(exc.name.split(".")[0]):
                notes.append(f"{module_name} is not installed: its checks are skipped")
                continue
            raise
        checks.extend(module.validation_checks())
    return checks, notes


def all_checks() -> Tuple[List[Check], List[str]]:
    extra, notes = plugin_checks()
    checks = builtin_checks() + extra
    names: Dict[str, int] = {}
    for c in checks:
        names[c.name] = names.get(c.name, 0) + 1
    dupes = [n for n, k in names.items() if k > 1]
    if dupes:
        raise ValueError(f"check names must be unique: {', '.join(dupes)}")
    return checks, notes


def checks_for(mode: str, only: Sequence[str] = ()) -> Tuple[List[Check], List[str]]:
    if mode not in (QUICK, FULL):
        raise ValueError(f"mode = {mode!r}: allowed {QUICK}, {FULL}")
    checks, notes = all_checks()
    chosen = [c for c in checks if mode in c.modes]
    if only:
        known = {c.name for c in checks}
        unknown = [n for n in only if n not in known]
        if unknown:
            raise ValueError(f"--check {', '.join(unknown)}: allowed {', '.join(sorted(known))}")
        left_out = [c.name for c in chosen if c.name not in only]
        chosen = [c for c in chosen if c.name in only]
        if left_out:  # the page says so, so a partial regeneration is not read as the whole suite
            notes = [*notes, f"not run this time (--check chose the others): {', '.join(left_out)}"]
    return chosen, notes
