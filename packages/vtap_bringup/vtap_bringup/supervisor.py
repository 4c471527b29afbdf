"""Start the vtap nodes as separate processes and watch them: a node that exits is reported, never silently lost.

    with NodeSet(["sim", "tapper", "recorder"], scenario="scenarios/smoke.yaml") as nodes:
        nodes.check()          # raises NodeExited naming the node, its pid and how it ended
"""
from __future__ import annotations

import ctypes
import os
import pathlib
import signal
import subprocess
import sys
import threading
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence

# node name -> (module with main(), params file in msgs_config/params)
NODES: Dict[str, tuple] = {
    "sim": ("vtap_sim.simulation_node", "vtap_sim.yaml"),
    "tapper": ("vtap_tapper.tapper_node", "vtap_tapper.yaml"),
    "recorder": ("vtap_recorder.recorder_node", "vtap_recorder.yaml"),
    "bridge": ("vtap_bridge.foxglove_bridge_node", "vtap_bridge.yaml"),
}


# Set in a supervised node's environment: the pid of the process that must outlive it (see die_with_supervisor).
SUPERVISOR_PID_ENV = "VTAP_SUPERVISOR_PID"
_PR_SET_PDEATHSIG = 1  # linux/prctl.h


def die_with_supervisor() -> None:
    """In a node started by NodeSet: have the kernel send this process SIGINT (a clean rclpy shutdown) when its
    supervisor dies, so a supervisor that is killed (SIGKILL, a crash) leaves no node behind still serving its
    topics and actions on the domain. Linux only; a no-op elsewhere or when not supervised.
    The signal follows the *thread* that started the node, so NodeSet.start() belongs in the main thread."""
    supervisor = os.environ.get(SUPERVISOR_PID_ENV)
    if not supervisor or not sys.platform.startswith("linux"):
        return
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGINT), 0, 0, 0) != 0:
        return  # not fatal: the supervisor still stops its nodes on a normal exit
    if os.getppid() != int(supervisor):  # it died before the request took effect
        os.kill(os.getpid(), signal.SIGINT)


def stop_on_signals() -> threading.Event:
    """An event set by SIGINT or SIGTERM, for a supervisor's watch loop (`while not stop.is_set()`). SIGINT is
    caught explicitly rather than left to raise KeyboardInterrupt: in full test runs `vtap sila` never saw a
    KeyboardInterrupt within 45 s of a SIGINT (an inherited or replaced disposition is suspected), and a flag works
    whatever the loop is waiting in. Main thread only (Python's rule for signal handlers)."""
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    return stop


class NodeExited(RuntimeError):
    """A supervised node ended while it should be running."""

    def __init__(self, name: str, pid: int, returncode: int) -> None:
        self.name, self.pid, self.returncode = name, pid, returncode
        super().__init__(f"node {name} (pid {pid}) {describe_exit(returncode)}")


def describe_exit(returncode: int) -> str:
    if returncode < 0:
        try:
            sig = signal.Signals(-returncode).name
        except ValueError:
            sig = str(-returncode)
        return f"was killed by signal {sig}"
    return f"exited with code {returncode}"


def find_params_file(name: str) -> Optional[pathlib.Path]:
    """msgs_config/params/<file> of the checkout we run from (cwd or a parent), or None."""
    filename = NODES[name][1]
    for base in [pathlib.Path.cwd(), *pathlib.Path.cwd().parents]:
        candidate = base / "msgs_config" / "params" / filename
        if candidate.is_file():
            return candidate
    return None


def node_argv(name: str, ros_args: Sequence[str] = ()) -> List[str]:
    """argv for the node's main(): the params file of the checkout unless one is given, then ros_args."""
    args = list(ros_args)
    if "--params-file" not in args:
        params = find_params_file(name)
        if params is not None:
            # the file first, so that -p overrides given on the command line win over it
            at = args.index("--ros-args") + 1 if "--ros-args" in args else len(args)
            if "--ros-args" not in args:
                args.append("--ros-args")
                at += 1
            args[at:at] = ["--params-file", str(params)]
    return [f"vtap_{name}", *args]


@dataclass
class Supervised:
    name: str
    proc: subprocess.Popen


class NodeSet:
    """The node set as child processes (`vtap node <name>`), stopped (SIGINT, then SIGKILL) on exit; they also
    stop by themselves if this process dies without stopping them (die_with_supervisor)."""

    def __init__(self, names: Sequence[str] = ("sim", "tapper"), scenario: Optional[str] = None,
                 log_dir: Optional[pathlib.Path] = None,
                 parameters: Optional[Dict[str, Dict[str, object]]] = None) -> None:
        self.names = list(names)
        self.scenario = scenario
        self.log_dir = log_dir
        self.parameters = parameters or {}  # node name -> {parameter: value}, given as -p name:=value
        self.nodes: List[Supervised] = []

    def start(self) -> "NodeSet":
        env = dict(os.environ)
        env[SUPERVISOR_PID_ENV] = str(os.getpid())
        for name in self.names:
            params: Dict[str, object] = {}
            if name == "sim" and self.scenario:
                params["scenario_path"] = pathlib.Path(self.scenario).resolve()
            if name == "recorder":  # idle until a run starts a bag (vtap/recorder/start names it by run id)
                params["autostart"] = "false"
            params.update(self.parameters.get(name, {}))
            ros_args: List[str] = ["--ros-args"] if params else []
            for key, value in params.items():
                ros_args += ["-p", f"{key}:={value}"]
            cmd = [sys.executable, "-m", "vtap_bringup.cli", "node", name, *ros_args]
            out = None
            if self.log_dir is not None:
                self.log_dir.mkdir(parents=True, exist_ok=True)
                out = open(self.log_dir / f"{name}.log", "w", encoding="utf-8")  # noqa: SIM115 (kept open)
            proc = subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT if out else None)
            if out is not None:
                out.close()
            self.nodes.append(Supervised(name, proc))
        return self

    def check(self) -> None:
        """Raise NodeExited for the first node that is no longer running."""
        for node in self.nodes:
            code = node.proc.poll()
            if code is not None:
                raise NodeExited(node.name, node.proc.pid, code)

    def stop(self, timeout_s: float = 10.0) -> None:
        for node in self.nodes:
            if node.proc.poll() is None:
                node.proc.send_signal(signal.SIGINT)
        for node in self.nodes:
            try:
                node.proc.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                node.proc.kill()
                node.proc.wait()

    def __enter__(self) -> "NodeSet":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()
