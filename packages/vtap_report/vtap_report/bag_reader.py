"""Read a rosbag2 bag with MCAP storage (a directory with metadata.yaml and .mcap files) or a single .mcap file.

    bag = Bag("runs/tiny-.../bag")             # or Bag("file.mcap")
    bag.topics()                               # {"/vtap/particles": "sensor_msgs/msg/PointCloud2", ...}
    for m in bag.messages(["/clock"]):         # decoded with the bag's own ros2msg schemas, log-time order
        m.topic, m.log_time_ns, m.message.clock.sec
    bag.metadata()                             # MCAP metadata records {name: {key: value}}
    bag.attachments()                          # MCAP attachments {name: bytes}

No rclpy: the `mcap` reader and the `mcap_ros2` CDR decoder only, so a bag from a real ROS 2 install (or from any
other rosbag2 writer) reads the same as ours. A file cut short (a recorder killed mid-run) is read up to its last
complete record; `truncated` then names the file.
"""
from __future__ import annotations

import heapq
import pathlib
from dataclasses import dataclass
from typing import Any, Dict, Iterable, Iterator, List, Optional, Union



class BagError(ValueError):
    """The bag cannot be read; the message names the file and what is wrong."""


@dataclass(frozen=True)
class BagMessage:
    topic: str
    type_name: str          # e.g. "sensor_msgs/msg/PointCloud2" (the schema name)
    log_time_ns: int        # receive time at the recorder
    publish_time_ns: int
    message: Any            # the decoded message (attributes named as in the .msg)


def _mcap_files(path: pathlib.Path) -> List[pathlib.Path]:
    """The bag's files, listed as the recorder lists them (metadata.yaml's order, else by split index)."""
    from vtap_recorder.bag_reader import BagError as ListingError
    from vtap_recorder.bag_reader import bag_files

    try:
        return bag_files(path)
    except ListingError as exc:
        raise BagError(str(exc)) from None


class Bag:
    """A rosbag2 MCAP bag; every read opens its files afresh (iterators are independent)."""

    def __init__(self, path: Union[str, pathlib.Path]) -> None:
        self.path = pathlib.Path(path)
        self.files = _mcap_files(self.path)
        self.truncated: List[pathlib.Path] = []

    def _reader(self, stream):
        from mcap.reader import make_reader
        from mcap_ros2.decoder import DecoderFactory

        return make_reader(stream, decoder_factories=[DecoderFactory()])

    def topics(self) -> Dict[str, str]:
        """Topic -> type name over all files (from the summary; a file without one is scanned)."""
        out: Dict[str, str] = {}
        for f in self.files:
            summary = None
            with open(f, "rb") as stream:
                try:
                    summary = self._reader(stream).get_summary()
                except Exception:  # no summary section (file cut short): scanned below
                    summary = None
                if summary is not None:
                    for ch in summary.channels.values():
                        schema = summary.schemas.get(ch.schema_id)
                        out[ch.topic] = schema.name if schema else ""
                    continue
            for m in self._scan_file(f, None, decode=False):
                out.setdefault(m.topic, m.type_name)
        return out

    def messages(self, topics: Optional[Iterable[str]] = None) -> Iterator[BagMessage]:
        """Decoded messages of the given topics (all if None), all files merged in log-time order."""
        wanted = None if topics is None else set(topics)
        streams = [self._iter_file(f, wanted) for f in self.files]
        if len(streams) == 1:
            yield from streams[0]
        else:
            yield from heapq.merge(*streams, key=lambda m: m.log_time_ns)

    def _has_summary(self, f: pathlib.Path) -> bool:
        with open(f, "rb") as stream:
            try:
                return self._reader(stream).get_summary() is not None
            except Exception:
                return False

    def _iter_file(self, f: pathlib.Path, wanted: Optional[set]) -> Iterator[BagMessage]:
        if not self._has_summary(f):
            yield from self._scan_file(f, wanted, decode=True)
            return
        with open(f, "rb") as stream:
            reader = self._reader(stream)
            it = reader.iter_decoded_messages(topics=None if wanted is None else sorted(wanted), log_time_order=True)
            for schema, channel, message, decoded in it:
                yield BagMessage(channel.topic, schema.name if schema else "", message.log_time, message.publish_time,
                                 decoded)

    def _scan_file(self, f: pathlib.Path, wanted: Optional[set], decode: bool) -> Iterator[BagMessage]:
        """Read a file record by record (no summary, e.g. its writer was killed) up to the last complete record.
        Messages come in file order, which a rosbag2 writer keeps close to log-time order."""
        from mcap.records import Channel, Message, Schema
        from mcap.stream_reader import StreamReader
        from mcap_ros2.decoder import DecoderFactory

        factory = DecoderFactory()
        schemas: Dict[int, Schema] = {}
        channels: Dict[int, Channel] = {}
        decoders: Dict[int, Any] = {}
        complete = False
        with open(f, "rb") as stream:
            records = StreamReader(stream).records
            while True:
                try:
                    record = next(records)
                except StopIteration:
                    complete = True
                    break
                except Exception:  # a record cut short: the file ends here
                    break
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Message):
                    ch = channels.get(record.channel_id)
                    if ch is None or (wanted is not None and ch.topic not in wanted):
                        continue
                    schema = schemas.get(ch.schema_id)
                    decoded = None
                    if decode:
                        if ch.id not in decoders:
                            decoders[ch.id] = factory.decoder_for(ch.message_encoding, schema)
                            if decoders[ch.id] is None:
                                raise BagError(f"{f}: topic {ch.topic}: no decoder for message encoding "
                                               f"{ch.message_encoding!r} (schema {schema.name if schema else None})")
                        decoded = decoders[ch.id](record.data)
                    yield BagMessage(ch.topic, schema.name if schema else "", record.log_time, record.publish_time,
                                     decoded)
        if not complete and f not in self.truncated:
            self.truncated.append(f)

    def metadata(self) -> Dict[str, Dict[str, str]]:
        """MCAP metadata records by name (the 'rosbag2' record, the recorder's 'vtap.*' records, ...)."""
        out: Dict[str, Dict[str, str]] = {}
        for f in self.files:
            with open(f, "rb") as stream:
                try:
                    for rec in self._reader(stream).iter_metadata():
                        out.setdefault(rec.name, {}).update(dict(rec.metadata))
                except Exception:  # a cut-short file: the records may be lost, the messages are not
                    continue
        return out

    def attachments(self) -> Dict[str, bytes]:
        """MCAP attachments by name."""
        out: Dict[str, bytes] = {}
        for f in self.files:
            with open(f, "rb") as stream:
                try:
                    for att in self._reader(stream).iter_attachments():
                        out[att.name] = bytes(att.data)
                except Exception:
                    continue
        return out
