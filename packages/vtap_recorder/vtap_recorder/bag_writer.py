"""Write a rosbag2 bag: a directory with metadata.yaml and MCAP files in the `ros2` profile (no ROS needed here).

    writer = BagWriter(path, chunk_size_bytes=1 << 20)
    writer.add_topic("/clock", "rosgraph_msgs/msg/Clock", schema_text, type_hash, offered_qos_yaml)
    writer.write("/clock", cdr_bytes, log_time_ns, publish_time_ns)
    writer.flush()          # close the open chunk and hand it to the OS: a SIGKILL after this loses nothing before
    writer.close()          # summary + index, the rosbag2 metadata record, metadata.yaml

Files are `<bag name>_<index>.mcap`; `split()` (or a size/duration limit) closes one and opens the next, which gets
every schema, channel and metadata record again so each file can be read alone (like rosbag2's split files).
"""
from __future__ import annotations

import os
import pathlib
import time
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import yaml
from mcap.writer import CompressionType, Writer

from vtap_recorder import qos as qos_yaml

ROS_DISTRO = "jazzy"
METADATA_VERSION = 9
COMPRESSIONS = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}


@dataclass
class Topic:
    name: str
    type: str
    schema_text: str
    type_hash: str
    offered_qos_yaml: str
    message_count: int = 0


@dataclass
class FileStats:
    path: str
    message_count: int = 0
    start_ns: Optional[int] = None
    end_ns: Optional[int] = None
    bytes_written: int = 0


@dataclass
class BagSummary:
    path: pathlib.Path
    message_count: int
    start_ns: int
    end_ns: int
    topics: Dict[str, int] = field(default_factory=dict)
    files: List[str] = field(default_factory=list)


def metadata_dict(topics: List[Topic], files: List[FileStats], custom_data: Dict[str, str],
                  compression_mode: str = "", ros_distro: str = ROS_DISTRO) -> dict:
    """rosbag2_bagfile_information (version 9) for these topics and files."""
    starts = [f.start_ns for f in files if f.start_ns is not None]
    ends = [f.end_ns for f in files if f.end_ns is not None]
    start = min(starts) if starts else 0
    end = max(ends) if ends else start
    return {
        "version": METADATA_VERSION,
        "storage_identifier": "mcap",
        "duration": {"nanoseconds": end - start},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": sum(f.message_count for f in files),
        "topics_with_message_count": [
            {"topic_metadata": {"name": t.name, "type": t.type, "serialization_format": "cdr",
                                "offered_qos_profiles": qos_yaml.parse_offered(t.offered_qos_yaml),
                                "type_description_hash": t.type_hash},
             "message_count": t.message_count}
            for t in topics],
        "compression_format": "",
        "compression_mode": compression_mode,
        "relative_file_paths": [f.path for f in files],
        "files": [{"path": f.path,
                   "starting_time": {"nanoseconds_since_epoch": f.start_ns or 0},
                   "duration": {"nanoseconds": (f.end_ns or 0) - (f.start_ns or 0)},
                   "message_count": f.message_count} for f in files],
        "custom_data": dict(custom_data),
        "ros_distro": ros_distro,
    }


def write_metadata_yaml(bag_dir: pathlib.Path, info: dict) -> None:
    text = yaml.safe_dump({"rosbag2_bagfile_information": info}, default_flow_style=False, sort_keys=False)
    tmp = bag_dir / "metadata.yaml.tmp"
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, bag_dir / "metadata.yaml")


def serialized_metadata(info: dict) -> Dict[str, str]:
    """The MCAP metadata record `rosbag2` that rosbag2 writes into each file (its own copy of the bag info)."""
    return {"serialized_metadata": yaml.safe_dump(info, default_flow_style=False, sort_keys=False).strip(),
            "ROS_DISTRO": info.get("ros_distro", ROS_DISTRO)}


class BagWriter:
    """One bag directory; not thread-safe (the recorder serialises calls)."""

    def __init__(self, path: pathlib.Path, chunk_size_bytes: int = 1 << 20, compression: str = "zstd",
                 max_file_size_bytes: int = 0, max_file_duration_s: float = 0.0,
                 custom_data: Optional[Dict[str, str]] = None) -> None:
        if compression not in COMPRESSIONS:
            raise ValueError(f"compression: {compression!r} is not one of {', '.join(COMPRESSIONS)}")
        self.path = pathlib.Path(path)
        if (self.path / "metadata.yaml").exists() or any(self.path.glob("*.mcap")):
            raise FileExistsError(f"bag {self.path} exists already (choose another bag name)")
        self.path.mkdir(parents=True, exist_ok=True)
        self.name = self.path.name
        self.chunk_size_bytes = int(chunk_size_bytes)
        self.compression = compression
        self.max_file_size_bytes = int(max_file_size_bytes)
        self.max_file_duration_ns = int(max_file_duration_s * 1e9)
        self.custom_data: Dict[str, str] = dict(custom_data or {})
        self.topics: Dict[str, Topic] = {}
        self.files: List[FileStats] = []
        self._metadata: List[Tuple[str, Dict[str, str]]] = []
        self._attachments: List[Tuple[str, str, bytes, int]] = []
        self._channel_ids: Dict[str, int] = {}
        self._schema_ids: Dict[str, int] = {}
        self._writer: Optional[Writer] = None
        self._stream = None
        self._file_opened_ns = 0
        self.closed = False
        self._open_file()
        write_metadata_yaml(self.path, self._info())

    # ---- files -------------------------------------------------------------------------------------------------
    def _open_file(self) -> None:
        index = len(self.files)
        relative = f"{self.name}_{index}.mcap"
        self._stream = open(self.path / relative, "wb")  # noqa: SIM115 (closed in _close_file)
        self._writer = Writer(self._stream, chunk_size=self.chunk_size_bytes,
                              compression=COMPRESSIONS[self.compression])
        self._writer.start(profile="ros2", library="vtap_recorder")
        self.files.append(FileStats(path=relative))
        self._file_opened_ns = time.time_ns()
        self._channel_ids.clear()
        self._schema_ids.clear()
        for topic in self.topics.values():
            self._register(topic)
        for name, data in self._metadata:
            self._writer.add_metadata(name, data)
        for name, media_type, data, log_time in self._attachments:
            self._writer.add_attachment(create_time=log_time, log_time=log_time, name=name, media_type=media_type,
                                        data=data)
        self._writer.flush()

    def _close_file(self) -> None:
        assert self._writer is not None and self._stream is not None
        self._writer.add_metadata("rosbag2", serialized_metadata(self._info()))
        self._writer.finish()
        self._stream.flush()
        os.fsync(self._stream.fileno())
        self._stream.close()
        self.files[-1].bytes_written = (self.path / self.files[-1].path).stat().st_size
        self._writer = None
        self._stream = None

    def _register(self, topic: Topic) -> None:
        assert self._writer is not None
        if topic.type not in self._schema_ids:
            self._schema_ids[topic.type] = self._writer.register_schema(
                name=topic.type, encoding="ros2msg", data=topic.schema_text.encode("utf-8"))
        self._channel_ids[topic.name] = self._writer.register_channel(
            topic=topic.name, message_encoding="cdr", schema_id=self._schema_ids[topic.type],
            metadata={"offered_qos_profiles": topic.offered_qos_yaml, "topic_type_hash": topic.type_hash})

    def _info(self) -> dict:
        return metadata_dict(list(self.topics.values()), self.files, self.custom_data)

    # ---- what the recorder calls --------------------------------------------------------------------------------
    def add_topic(self, name: str, type_name: str, schema_text: str, type_hash: str, offered_qos_yaml: str) -> None:
        if name in self.topics:
            return
        topic = Topic(name, type_name, schema_text, type_hash, offered_qos_yaml)
        self.topics[name] = topic
        self._register(topic)

    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int) -> None:
        assert self._writer is not None, "the bag is closed"
        if self._limit_reached(log_time_ns):
            self.split()
        self._writer.add_message(channel_id=self._channel_ids[topic], log_time=log_time_ns, data=data,
                                 publish_time=publish_time_ns)
        t = self.topics[topic]
        t.message_count += 1
        f = self.files[-1]
        f.message_count += 1
        f.start_ns = log_time_ns if f.start_ns is None else min(f.start_ns, log_time_ns)
        f.end_ns = log_time_ns if f.end_ns is None else max(f.end_ns, log_time_ns)

    def _limit_reached(self, now_ns: int) -> bool:
        f = self.files[-1]
        if f.message_count == 0:
            return False
        if self.max_file_size_bytes and self._stream is not None and self._stream.tell() >= self.max_file_size_bytes:
            return True
        return bool(self.max_file_duration_ns and f.start_ns is not None
                    and now_ns - f.start_ns >= self.max_file_duration_ns)

    def add_metadata(self, name: str, data: Dict[str, str]) -> None:
        """An MCAP metadata record (string -> string), repeated in every file of the bag."""
        data = {str(k): str(v) for k, v in data.items()}
        self._metadata = [(n, d) for n, d in self._metadata if n != name] + [(name, data)]
        assert self._writer is not None
        self._writer.add_metadata(name, data)
        self._stream.flush()

    def add_attachment(self, name: str, media_type: str, data: bytes, log_time_ns: Optional[int] = None) -> None:
        """An MCAP attachment, written now (it survives a kill) and again at the start of every later file."""
        entry = (name, media_type, bytes(data), log_time_ns or time.time_ns())
        self._attachments = [a for a in self._attachments if a[0] != name] + [entry]
        assert self._writer is not None
        self._writer.add_attachment(create_time=entry[3], log_time=entry[3], name=name, media_type=media_type,
                                    data=entry[2])
        self._stream.flush()

    def flush(self) -> None:
        """Close the open chunk and write it out (no fsync: the page cache survives a killed process)."""
        if self._writer is not None:
            self._writer.flush()

    def file_size_bytes(self) -> int:
        return self._stream.tell() if self._stream is not None else 0

    def split(self) -> None:
        """Close the current file (complete, indexed) and continue in the next one."""
        self._close_file()
        self._open_file()
        write_metadata_yaml(self.path, self._info())

    def close(self) -> BagSummary:
        if not self.closed:
            self._close_file()
            write_metadata_yaml(self.path, self._info())
            self.closed = True
        info = self._info()
        return BagSummary(path=self.path, message_count=info["message_count"],
                          start_ns=info["starting_time"]["nanoseconds_since_epoch"],
                          end_ns=info["starting_time"]["nanoseconds_since_epoch"] + info["duration"]["nanoseconds"],
                          topics={t.name: t.message_count for t in self.topics.values()},
                          files=[f.path for f in self.files])
