"""`vtap doctor`: report the versions of everything vtap runs on and whether each piece loads."""
import argparse
import importlib
import importlib.metadata
import os
import platform
import sys
from dataclasses import dataclass
from typing import Callable, List

from vtap_ros_util.service_profile import PROFILE_FILE, nodes_profiles_file

from vtap_bringup.commands import Command


@dataclass
class Check:
    name: str
    ok: bool
    detail: str


def _dist_version(name: str) -> str:
    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def check_python() -> Check:
    ok = sys.version_info[:2] == (3, 11)
    detail = f"{platform.python_version()} at {sys.executable}"
    return Check("python", ok, detail if ok else detail + " (the ROS wheels need CPython 3.11)")


def check_ros() -> Check:
    import rclpy  # noqa: F401  (imported to prove it loads)

    distro = os.environ.get("ROS_DISTRO", "jazzy")
    versions = f"rclpy {_dist_version('ros-rclpy')} (ros-jazzy-rclpy {_dist_version('ros-jazzy-rclpy')})"
    return Check("ros", True, f"ROS 2 {distro}, {versions}")


def check_rmw() -> Check:
    import rclpy
    from rclpy.utilities import get_rmw_implementation_identifier

    # Initialising loads the rmw library; localhost-only so that a check never talks to the network.
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        rmw = get_rmw_implementation_identifier()
    finally:
        rclpy.shutdown(context=context)
    versions = f"{_dist_version('ros-rmw-fastrtps-cpp')}, Fast DDS {_dist_version('ros-fastrtps')}"
    profiles = nodes_profiles_file()
    if profiles == str(PROFILE_FILE):
        versions += f"; the nodes' Fast DDS profiles: vtap's ({profiles}: service responses wait 2 s for discovery)"
    elif profiles is not None:
        if not os.path.isfile(profiles):
            return Check("rmw", False, f"{rmw} {versions}; FASTRTPS_DEFAULT_PROFILES_FILE={profiles}: no such file")
        versions += f"; the nodes' Fast DDS profiles: yours ({profiles}; give it a 'service' data_writer profile)"
    return Check("rmw", True, f"{rmw} {versions}")


def check_interfaces() -> Check:
    from rclpy.type_support import check_for_type_support

    import vtap_interfaces.action as actions
    import vtap_interfaces.msg as msgs
    import vtap_interfaces.srv as srvs

    types = [msgs.PackingMetrics, msgs.TapReport, srvs.LoadScenario, actions.RunTaps, actions.Pour]
    for t in types:
        check_for_type_support(t)  # raises if the C type support library does not load
    names = ", ".join(t.__name__ for t in types)
    return Check("vtap_interfaces", True, f"type support loads for {names}")


def check_engine() -> Check:
    engine = importlib.import_module("vtap_engine")
    if not hasattr(engine, "__version__"):
        return Check("engine", False, f"vtap_engine at {list(getattr(engine, '__path__', []))} is not a built engine")
    info = engine.build_info() if hasattr(engine, "build_info") else {}
    parts = [f"vtap_engine {engine.__version__}"]
    parts += [f"{k} {v}" for k, v in sorted(info.items())]
    return Check("engine", True, ", ".join(parts))


def check_bridges() -> Check:
    import foxglove  # noqa: F401  (the Foxglove WebSocket bridge, vtap bridge)

    from vtap_sila.generated.tappeddensitytester import TappedDensityTesterFeature  # sila2 parses the definition

    return Check("bridges", True, f"foxglove-sdk {_dist_version('foxglove-sdk')}, sila2 {_dist_version('sila2')} "
                                  f"({TappedDensityTesterFeature.fully_qualified_identifier} loads)")


CHECKS: List[Callable[[], Check]] = [check_python, check_ros, check_rmw, check_interfaces, check_engine,
                                     check_bridges]


def run_checks() -> List[Check]:
    results = []
    for check in CHECKS:
        name = check.__name__.removeprefix("check_")
        try:
            results.append(check())
        except Exception as exc:  # a check that cannot even run is a failed check, with the reason
            results.append(Check(name, False, f"{type(exc).__name__}: {exc}"))
    return results


def add_arguments(parser: argparse.ArgumentParser) -> None:
    del parser  # no options yet


def run(args: argparse.Namespace) -> int:
    del args
    results = run_checks()
    width = max(len(r.name) for r in results)
    for r in results:
        print(f"{'ok  ' if r.ok else 'FAIL'} {r.name:<{width}}  {r.detail}")
    failed = [r.name for r in results if not r.ok]
    if failed:
        print(f"vtap doctor: {len(failed)} check(s) failed: {', '.join(failed)}; each line says why "
              "(`make setup` (re)builds a missing or stale install).")
        return 1
    print("vtap doctor: all checks passed")
    return 0


COMMAND = Command("doctor", "Report versions of Python, ROS, rmw, CGAL and the engine, and check that each loads.",
                  add_arguments, run)
