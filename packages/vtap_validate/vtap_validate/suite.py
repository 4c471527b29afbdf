"""Run the checks of a mode: each prints its comparisons as it finishes; the outcomes, a JSON summary, the plots
and the Markdown page go to the output directory. What `vtap validate` calls."""
from __future__ import annotations

import json
import pathlib
import sys
import traceback
from typing import List, Optional, Sequence, TextIO, Tuple

from vtap_validate import markdown
from vtap_validate.registry import Check, Context, Outcome, checks_for
from vtap_validate.run_cache import RunCache


def run_suite(mode: str, out_dir: pathlib.Path, scenarios_dir: pathlib.Path, cache_dir: pathlib.Path,
              only: Sequence[str] = (), reuse: bool = True, markdown_path: Optional[pathlib.Path] = None,
              command: str = "vtap validate", stream: Optional[TextIO] = None,
              threads: int = 1, jobs: int = 1) -> Tuple[int, List[Tuple[Check, Outcome]]]:
    """Returns (exit status: 0 all deciding checks passed, 1 one failed or errored; the outcomes)."""
    stream = stream or sys.stdout
    checks, notes = checks_for(mode, only)
    out_dir.mkdir(parents=True, exist_ok=True)
    cache = RunCache(cache_dir, threads=threads, reuse=reuse, jobs=jobs)
    ctx = Context(mode=mode, cache=cache, scenarios_dir=scenarios_dir, out_dir=out_dir)
    for n in notes:
        print(f"vtap validate: note: {n}", file=stream, flush=True)
    results: List[Tuple[Check, Outcome]] = []
    for check in checks:
        print(f"\n== {check.name}: {check.title} ({mode})", file=stream, flush=True)
        try:
            outcome = check.run(ctx)
        except Exception as exc:  # noqa: BLE001 -- one broken check must not hide the others' results
            outcome = Outcome(error=f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=4)}")
        results.append((check, outcome))
        for c in outcome.comparisons:
            print("  " + c.line(), file=stream, flush=True)
        for p in outcome.plots:
            print(f"  plot: {p}", file=stream, flush=True)
        if outcome.error:
            print(f"  ERROR: {outcome.error}", file=stream, flush=True)
        verdict = ("informational" if not check.decides(mode) else "PASS" if outcome.passed else "FAIL")
        print(f"  -> {check.name}: {verdict}", file=stream, flush=True)
    failed = [c.name for c, o in results if c.decides(mode) and not o.passed]
    runs = [json.loads(p.read_text()) for p in sorted(cache.directory.glob("*.json"))
            if p.name in cache._memory]  # the runs this suite used
    summary = {"mode": mode, "failed": failed,
               "checks": [{"name": c.name, "title": c.title, "decides": c.decides(mode), "passed": o.passed,
                           "error": o.error, "comparisons": [x.to_dict() for x in o.comparisons],
                           "plots": [str(p) for p in o.plots]} for c, o in results]}
    (out_dir / "results.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")
    md_path = markdown_path or (out_dir / "validation.md")
    md_path.parent.mkdir(parents=True, exist_ok=True)
    md_path.write_text(markdown.render(results, mode, command, md_path, runs, notes), encoding="utf-8")
    deciding = [c for c, _ in results if c.decides(mode)]
    informational = len(results) - len(deciding)
    print(f"\nvtap validate: {len(deciding) - len(failed)} of {len(deciding)} checks passed"
          + (f", {informational} informational" if informational else "")
          + (f"; FAILED: {', '.join(failed)}" if failed else "") + f"; report {md_path}", file=stream, flush=True)
    return (1 if failed else 0), results
