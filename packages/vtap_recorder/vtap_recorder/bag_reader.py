"""Read rosbag2 MCAP bags (ours or rosbag2's): info, messages in time order, and repair of a file cut short.

A bag is a directory with metadata.yaml and MCAP files, or a single .mcap file. Reading uses the files' summary
and index (the `mcap` reader); a file without them (the recorder was killed) is refused with a pointer to
`vtap bag repair`, which rebuilds it from every complete record (all chunks but the one being written).
"""
from __future__ import annotations

import datetime as dt
import heapq
import pathlib
import shutil
from dataclasses import dataclass, field
from typing import Dict, Iterator, List, Optional, Sequence, Tuple

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Attachment, Channel, Chunk, Message, Metadata, Schema
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap.writer import Writer

from vtap_recorder.bag_writer import (COMPRESSIONS, FileStats, Topic, metadata_dict, serialized_metadata,
                                      write_metadata_yaml)


class BagError(RuntimeError):
    """The path is not a readable bag; the message says what is wrong and what to do."""


@dataclass
class BagMessage:
    topic: str
    type: str
    data: bytes
    log_time_ns: int
    publish_time_ns: int
    sequence: int = 0


@dataclass
class TopicInfo:
    name: str
    type: str
    message_count: int
    offered_qos_yaml: str
    type_hash: str
    schema_text: str


@dataclass
class BagInfo:
    path: pathlib.Path
    files: List[pathlib.Path]
    size_bytes: int
    start_ns: int
    end_ns: int
    message_count: int
    chunk_count: int
    topics: List[TopicInfo]
    metadata: Dict[str, Dict[str, str]] = field(default_factory=dict)
    attachments: List[Tuple[str, str, int]] = field(default_factory=list)   # name, media type, size
    ros_distro: str = ""
    custom_data: Dict[str, str] = field(default_factory=dict)


def bag_files(path: pathlib.Path) -> List[pathlib.Path]:
    """The MCAP files of a bag directory (metadata.yaml's order, else by split index) or the file itself."""
    path = pathlib.Path(path)
    if path.is_file():
        if path.suffix != ".mcap":
            raise BagError(f"{path}: not an .mcap file nor a bag directory")
        return [path]
    if not path.is_dir():
        raise BagError(f"{path}: no such bag (a directory with metadata.yaml and .mcap files, or an .mcap file)")
    try:
        meta = read_metadata_yaml(path)
    except yaml.YAMLError as exc:
        raise BagError(f"{path / 'metadata.yaml'}: not valid YAML ({exc})") from exc
    storage = (meta or {}).get("storage_identifier", "mcap")
    if storage != "mcap":
        raise BagError(f"{path / 'metadata.yaml'}: storage_identifier is {storage!r}; only 'mcap' bags are read")
    if meta and meta.get("relative_file_paths"):
        files = [path / p for p in meta["relative_file_paths"]]
        if all(f.is_file() for f in files):
            return files
    files = sorted(path.glob("*.mcap"), key=_split_index)
    if not files:
        raise BagError(f"{path}: no .mcap files in this directory")
    return files


def _split_index(p: pathlib.Path) -> Tuple[int, str]:
    stem = p.stem
    tail = stem.rsplit("_", 1)[-1]
    return (int(tail) if tail.isdigit() else 0, stem)


def read_metadata_yaml(path: pathlib.Path) -> Optional[dict]:
    meta = pathlib.Path(path) / "metadata.yaml"
    if not meta.is_file():
        return None
    data = yaml.safe_load(meta.read_text(encoding="utf-8")) or {}
    return data.get("rosbag2_bagfile_information")


def _summary(file: pathlib.Path, stream):
    reader = make_reader(stream)
    try:
        summary = reader.get_summary()
    except (McapError, OSError, ValueError, EOFError) as exc:
        raise BagError(f"{file}: no readable summary/index ({exc}); it was probably cut short (recorder killed): "
                       f"run `vtap bag repair {file.parent if file.parent.name else file}`") from exc
    if summary is None:
        raise BagError(f"{file}: the file has no summary section; run `vtap bag repair` on it")
    return reader, summary


def info(path: pathlib.Path) -> BagInfo:
    path = pathlib.Path(path)
    files = bag_files(path)
    topics: Dict[str, TopicInfo] = {}
    metadata: Dict[str, Dict[str, str]] = {}
    attachments: List[Tuple[str, str, int]] = []
    start, end, count, chunks, size = None, None, 0, 0, 0
    for file in files:
        size += file.stat().st_size
        with open(file, "rb") as stream:
            reader, summary = _summary(file, stream)
            stats = summary.statistics
            if stats is not None and stats.message_count:
                count += stats.message_count
                start = stats.message_start_time if start is None else min(start, stats.message_start_time)
                end = stats.message_end_time if end is None else max(end, stats.message_end_time)
            chunks += len(summary.chunk_indexes)
            for cid, channel in summary.channels.items():
                schema = summary.schemas.get(channel.schema_id)
                n = stats.channel_message_counts.get(cid, 0) if stats else 0
                if channel.topic in topics:
                    topics[channel.topic].message_count += n
                else:
                    topics[channel.topic] = TopicInfo(
                        channel.topic, schema.name if schema else "", n,
                        channel.metadata.get("offered_qos_profiles", ""), channel.metadata.get("topic_type_hash", ""),
                        schema.data.decode("utf-8", "replace") if schema else "")
            for record in reader.iter_metadata():
                metadata[record.name] = dict(record.metadata)
            seen = {a[0] for a in attachments}
            for att in reader.iter_attachments():
                if att.name not in seen:
                    attachments.append((att.name, att.media_type, len(att.data)))
    meta = read_metadata_yaml(path) if path.is_dir() else None
    return BagInfo(path=path, files=files, size_bytes=size, start_ns=start or 0, end_ns=end or 0,
                   message_count=count, chunk_count=chunks, topics=list(topics.values()), metadata=metadata,
                   attachments=attachments,
                   ros_distro=(meta or {}).get("ros_distro", metadata.get("rosbag2", {}).get("ROS_DISTRO", "")),
                   custom_data=dict((meta or {}).get("custom_data") or {}))


def attachment(path: pathlib.Path, name: str) -> Optional[bytes]:
    """The data of the last attachment with that name in the bag's files, or None."""
    found = None
    for file in bag_files(path):
        with open(file, "rb") as stream:
            reader, _ = _summary(file, stream)
            for att in reader.iter_attachments():
                if att.name == name:
                    found = att.data
    return found


def read_messages(path: pathlib.Path, topics: Optional[Sequence[str]] = None,
                  start_ns: Optional[int] = None) -> Iterator[BagMessage]:
    """Every message of the bag in log-time order (merged across split files)."""
    files = bag_files(path)
    streams = []

    def one(file: pathlib.Path) -> Iterator[Tuple[int, int, int, BagMessage]]:
        stream = open(file, "rb")  # noqa: SIM115 (closed below)
        streams.append(stream)
        reader, _ = _summary(file, stream)
        order = 0
        for schema, channel, message in reader.iter_messages(topics=list(topics) if topics else None,
                                                             start_time=start_ns, log_time_order=True):
            order += 1
            yield (message.log_time, files.index(file), order,
                   BagMessage(channel.topic, schema.name if schema else "", message.data, message.log_time,
                              message.publish_time, message.sequence))

    try:
        for *_, msg in heapq.merge(*(one(f) for f in files), key=lambda t: t[:3]):
            yield msg
    finally:
        for s in streams:
            s.close()


def format_info(i: BagInfo) -> str:
    def stamp(ns: int) -> str:
        t = dt.datetime.fromtimestamp(ns / 1e9, tz=dt.timezone.utc)
        return f"{t:%b %d %Y %H:%M:%S}.{ns % 1_000_000_000:09d} UTC ({ns // 1_000_000_000}.{ns % 1_000_000_000:09d})"

    def size(n: int) -> str:
        for unit in ("B", "KiB", "MiB", "GiB"):
            if n < 1024 or unit == "GiB":
                return f"{n:.1f} {unit}" if unit != "B" else f"{n} B"
            n /= 1024
        return str(n)

    width = max([len(t.name) for t in i.topics] + [1])
    type_width = max([len(t.type) for t in i.topics] + [1])
    lines = [f"Files:             {', '.join(str(f.name) for f in i.files)}",
             f"Bag size:          {size(i.size_bytes)}",
             "Storage id:        mcap",
             f"ROS Distro:        {i.ros_distro or '-'}",
             f"Duration:          {(i.end_ns - i.start_ns) / 1e9:.9f} s",
             f"Start:             {stamp(i.start_ns)}",
             f"End:               {stamp(i.end_ns)}",
             f"Messages:          {i.message_count}",
             f"Chunks:            {i.chunk_count}"]
    head = "Topic information: "
    for n, t in enumerate(sorted(i.topics, key=lambda t: t.name)):
        lines.append(f"{head if n == 0 else ' ' * len(head)}Topic: {t.name:<{width}} | Type: {t.type:<{type_width}} "
                     f"| Count: {t.message_count} | Serialization Format: cdr")
    if i.metadata:
        lines.append("Metadata:          " + ", ".join(sorted(i.metadata)))
    if i.attachments:
        lines.append("Attachments:       " + ", ".join(f"{n} ({m}, {size(s)})" for n, m, s in i.attachments))
    for key in ("run_id", "scenario", "seed", "engine_version"):
        if key in i.custom_data:
            lines.append(f"{key + ':':<19}{i.custom_data[key]}")
    return "\n".join(lines)


# ---- repair ----------------------------------------------------------------------------------------------------
@dataclass
class RepairResult:
    file: pathlib.Path
    repaired: bool            # False: the file was complete, left as it was
    messages: int
    chunks: int
    dropped_bytes: int        # the incomplete tail (the chunk being written when the recorder died)
    problem: str = ""


def _has_summary(file: pathlib.Path) -> bool:
    try:
        with open(file, "rb") as stream:
            return make_reader(stream).get_summary() is not None
    except Exception:  # noqa: BLE001 -- any failure to read the footer means: not complete
        return False


def repair_file(file: pathlib.Path, backup: bool = True, chunk_size_bytes: int = 1 << 20) -> RepairResult:
    """Rewrite an MCAP file cut short from every complete record; the incomplete tail is dropped."""
    file = pathlib.Path(file)
    if _has_summary(file):
        with open(file, "rb") as stream:
            stats = make_reader(stream).get_summary().statistics
        return RepairResult(file, False, stats.message_count if stats else 0, stats.chunk_count if stats else 0, 0)
    schemas: Dict[int, Schema] = {}
    channels: Dict[int, Channel] = {}
    messages: List[Message] = []
    metadata: List[Metadata] = []
    attachments: List[Attachment] = []
    chunks, good_end, problem = 0, 0, ""
    total = file.stat().st_size
    with open(file, "rb") as stream:
        reader = StreamReader(stream, emit_chunks=True, validate_crcs=True)
        try:
            for record in reader.records:
                if isinstance(record, Chunk):
                    for r in breakup_chunk(record, validate_crc=True):
                        _collect(r, schemas, channels, messages)
                    chunks += 1
                else:
                    _collect(record, schemas, channels, messages)
                    if isinstance(record, Metadata) and record.name != "rosbag2":
                        metadata.append(record)
                    elif isinstance(record, Attachment):
                        attachments.append(record)
                good_end = stream.tell()
        except Exception as exc:  # noqa: BLE001 -- the cut: a record that ends past the end of the file
            problem = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
    if not schemas and not messages:
        raise BagError(f"{file}: no complete MCAP record found ({problem or 'empty file'}); nothing to recover")
    tmp = file.with_suffix(".mcap.repairing")
    with open(tmp, "wb") as out:
        writer = Writer(out, chunk_size=chunk_size_bytes, compression=COMPRESSIONS["zstd"])
        writer.start(profile="ros2", library="vtap_recorder (repaired)")
        schema_ids = {sid: writer.register_schema(s.name, s.encoding, s.data) for sid, s in schemas.items()}
        channel_ids = {cid: writer.register_channel(c.topic, c.message_encoding, schema_ids.get(c.schema_id, 0),
                                                    dict(c.metadata)) for cid, c in channels.items()}
        for m in metadata:
            writer.add_metadata(m.name, dict(m.metadata))
        for a in attachments:
            writer.add_attachment(a.create_time, a.log_time, a.name, a.media_type, a.data)
        for m in messages:
            if m.channel_id in channel_ids:
                writer.add_message(channel_ids[m.channel_id], m.log_time, m.data, m.publish_time, m.sequence)
        topics, stats = _topics_and_stats(schemas, channels, messages, file.name)
        writer.add_metadata("rosbag2", serialized_metadata(metadata_dict(topics, [stats], {})))
        writer.finish()
    if backup:
        shutil.move(str(file), str(file) + ".bak")
    tmp.replace(file)
    return RepairResult(file, True, len(messages), chunks, total - good_end, problem)


def _collect(record, schemas, channels, messages) -> None:
    if isinstance(record, Schema):
        schemas[record.id] = record
    elif isinstance(record, Channel):
        channels[record.id] = record
    elif isinstance(record, Message):
        messages.append(record)


def _topics_and_stats(schemas, channels, messages, path: str) -> Tuple[List[Topic], FileStats]:
    counts: Dict[int, int] = {}
    for m in messages:
        counts[m.channel_id] = counts.get(m.channel_id, 0) + 1
    topics = []
    for cid, c in channels.items():
        s = schemas.get(c.schema_id)
        topics.append(Topic(c.topic, s.name if s else "", s.data.decode("utf-8", "replace") if s else "",
                            c.metadata.get("topic_type_hash", ""), c.metadata.get("offered_qos_profiles", ""),
                            counts.get(cid, 0)))
    times = [m.log_time for m in messages]
    stats = FileStats(path=path, message_count=len(messages), start_ns=min(times) if times else 0,
                      end_ns=max(times) if times else 0)
    return topics, stats


def repair(path: pathlib.Path, backup: bool = True) -> List[RepairResult]:
    """Repair every MCAP file of a bag directory (or one file), then rewrite metadata.yaml from the files."""
    path = pathlib.Path(path)
    if path.is_file():
        return [repair_file(path, backup=backup)]
    if not path.is_dir():
        raise BagError(f"{path}: no such bag")
    files = sorted(path.glob("*.mcap"), key=_split_index)
    if not files:
        raise BagError(f"{path}: no .mcap files in this directory")
    results = [repair_file(f, backup=backup) for f in files]
    rebuild_metadata_yaml(path)
    return results


def rebuild_metadata_yaml(path: pathlib.Path) -> dict:
    """metadata.yaml from the (complete) files themselves; custom_data of an older metadata.yaml is kept."""
    old = read_metadata_yaml(path) or {}
    files = sorted(path.glob("*.mcap"), key=_split_index)
    topics: Dict[str, Topic] = {}
    stats: List[FileStats] = []
    for file in files:
        with open(file, "rb") as stream:
            _, summary = _summary(file, stream)
        s = summary.statistics
        stats.append(FileStats(path=file.name, message_count=s.message_count if s else 0,
                               start_ns=s.message_start_time if s else 0, end_ns=s.message_end_time if s else 0))
        for cid, c in summary.channels.items():
            schema = summary.schemas.get(c.schema_id)
            n = s.channel_message_counts.get(cid, 0) if s else 0
            if c.topic in topics:
                topics[c.topic].message_count += n
            else:
                topics[c.topic] = Topic(c.topic, schema.name if schema else "", "",
                                        c.metadata.get("topic_type_hash", ""),
                                        c.metadata.get("offered_qos_profiles", ""), n)
    meta = metadata_dict(list(topics.values()), stats, dict(old.get("custom_data") or {}))
    write_metadata_yaml(path, meta)
    return meta
