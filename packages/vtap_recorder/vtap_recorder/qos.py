"""QoS profiles as rosbag2 writes them (`offered_qos_profiles`), and the QoS a recorder or player should use.

rosbag2 (metadata version 9, Jazzy) writes one entry per publisher that offered the topic:

    - history: keep_last          # unknown when the graph does not say
      depth: 10
      reliability: reliable       # best_effort | reliable | system_default | unknown
      durability: transient_local # volatile | transient_local | ...
      deadline: {sec: 0, nsec: 0}
      lifespan: {sec: 0, nsec: 0}
      liveliness: automatic
      liveliness_lease_duration: {sec: 0, nsec: 0}
      avoid_ros_namespace_conventions: false

In metadata.yaml the list is YAML; in the MCAP channel's `offered_qos_profiles` metadata it is the same list as text.
"""
from __future__ import annotations

from typing import Dict, Iterable, List

import yaml
from rclpy.duration import Duration
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile,
                       ReliabilityPolicy)

_INFINITE_NS = 0x7FFFFFFFFFFFFFFF


def _time(d: Duration) -> Dict[str, int]:
    ns = int(d.nanoseconds)
    if ns >= _INFINITE_NS:  # rmw's "infinite" (RMW_DURATION_INFINITE), written like rosbag2 does
        return {"sec": 9223372036, "nsec": 854775807}
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def _duration(d: Dict[str, int]) -> Duration:
    sec, nsec = int(d.get("sec", 0)), int(d.get("nsec", 0))
    if (sec, nsec) == (9223372036, 854775807) or (sec, nsec) == (2147483647, 4294967295):
        return Duration(nanoseconds=0)  # "infinite" offered = no constraint for us
    return Duration(seconds=sec, nanoseconds=nsec)


def profile_to_dict(qos: QoSProfile) -> dict:
    return {
        "history": qos.history.name.lower(),
        "depth": int(qos.depth),
        "reliability": qos.reliability.name.lower(),
        "durability": qos.durability.name.lower(),
        "deadline": _time(qos.deadline),
        "lifespan": _time(qos.lifespan),
        "liveliness": qos.liveliness.name.lower(),
        "liveliness_lease_duration": _time(qos.liveliness_lease_duration),
        "avoid_ros_namespace_conventions": bool(qos.avoid_ros_namespace_conventions),
    }


def profiles_to_yaml(profiles: Iterable[dict]) -> str:
    return yaml.safe_dump(list(profiles), default_flow_style=False, sort_keys=False).strip()


def _enum(enum_cls, value, default):
    if isinstance(value, int):
        try:
            return enum_cls(value)
        except ValueError:
            return default
    name = str(value).upper()
    return enum_cls[name] if name in enum_cls.__members__ else default


def dict_to_profile(d: dict, depth: int = 10) -> QoSProfile:
    """A QoSProfile a player can publish with, from one offered profile (unknown fields -> defaults)."""
    qos = QoSProfile(depth=max(1, int(d.get("depth", 0) or depth)))
    qos.history = HistoryPolicy.KEEP_LAST
    qos.reliability = _enum(ReliabilityPolicy, d.get("reliability", "reliable"), ReliabilityPolicy.RELIABLE)
    if qos.reliability in (ReliabilityPolicy.UNKNOWN, ReliabilityPolicy.SYSTEM_DEFAULT):
        qos.reliability = ReliabilityPolicy.RELIABLE
    qos.durability = _enum(DurabilityPolicy, d.get("durability", "volatile"), DurabilityPolicy.VOLATILE)
    if qos.durability in (DurabilityPolicy.UNKNOWN, DurabilityPolicy.SYSTEM_DEFAULT):
        qos.durability = DurabilityPolicy.VOLATILE
    qos.liveliness = LivelinessPolicy.AUTOMATIC
    qos.deadline = _duration(d.get("deadline", {}))
    qos.lifespan = _duration(d.get("lifespan", {}))
    return qos


def subscription_qos(offered: List[QoSProfile], depth: int) -> QoSProfile:
    """What a recorder subscribes with, so that it matches every publisher and gets what they keep.

    reliable only if every publisher offers reliable (a reliable reader does not match a best-effort writer);
    transient_local only if every publisher offers it (same rule for durability), like rosbag2's recorder.
    """
    qos = QoSProfile(depth=depth, history=HistoryPolicy.KEEP_LAST)
    qos.reliability = (ReliabilityPolicy.RELIABLE if offered and all(
        p.reliability == ReliabilityPolicy.RELIABLE for p in offered) else ReliabilityPolicy.BEST_EFFORT)
    qos.durability = (DurabilityPolicy.TRANSIENT_LOCAL if offered and all(
        p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in offered) else DurabilityPolicy.VOLATILE)
    return qos


def publisher_qos(offered: List[dict]) -> QoSProfile:
    """What a player publishes with: the first recorded publisher's profile (reliable/durable if any was)."""
    if not offered:
        return QoSProfile(depth=10)
    qos = dict_to_profile(offered[0])
    if any(str(p.get("durability", "")).lower() == "transient_local" for p in offered):
        qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    return qos


def parse_offered(text_or_list) -> List[dict]:
    """offered_qos_profiles from MCAP channel metadata (YAML text) or metadata.yaml (a list)."""
    if not text_or_list:
        return []
    data = yaml.safe_load(text_or_list) if isinstance(text_or_list, str) else text_or_list
    return [d for d in (data or []) if isinstance(d, dict)]
