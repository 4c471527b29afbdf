"""sensor_msgs/PointCloud2 -> numpy, by field name, offset and datatype (any field order, any padding).

    grains = decode_point_cloud(msg)       # {"x": float32[n], ..., "species": uint32[n]}

Only the fields present are returned; `require` names the ones a caller cannot do without and raises a
ValueError naming the missing field otherwise.
"""
from __future__ import annotations

from typing import Any, Dict, Iterable

import numpy as np

# sensor_msgs/PointField datatype constants -> numpy type.
_DATATYPES = {1: np.int8, 2: np.uint8, 3: np.int16, 4: np.uint16, 5: np.int32, 6: np.uint32, 7: np.float32,
              8: np.float64}

GRAIN_FIELDS = ("x", "y", "z", "radius")


def decode_point_cloud(msg: Any, require: Iterable[str] = GRAIN_FIELDS) -> Dict[str, np.ndarray]:
    n = int(msg.width) * int(msg.height)
    step = int(msg.point_step)
    data = msg.data if isinstance(msg.data, (bytes, bytearray, memoryview)) else bytes(bytearray(msg.data))
    buf = np.frombuffer(data, dtype=np.uint8)
    if buf.size < n * step:
        raise ValueError(f"PointCloud2.data: {buf.size} bytes, expected width*height*point_step = {n * step}")
    names, formats, offsets = [], [], []
    for f in msg.fields:
        if f.datatype not in _DATATYPES:
            raise ValueError(f"PointCloud2.fields[{f.name}].datatype: {f.datatype} is not a PointField type (1-8)")
        if int(f.count) != 1:
            continue
        dt = np.dtype(_DATATYPES[f.datatype]).newbyteorder(">" if msg.is_bigendian else "<")
        names.append(f.name)
        formats.append(dt)
        offsets.append(int(f.offset))
    missing = [r for r in require if r not in names]
    if missing:
        raise ValueError(f"PointCloud2.fields: no field {', '.join(missing)} (has {', '.join(names) or 'none'})")
    if n == 0:
        return {name: np.empty(0, dtype=fmt.newbyteorder("=")) for name, fmt in zip(names, formats, strict=True)}
    dtype = np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": step})
    points = np.frombuffer(buf[: n * step].tobytes(), dtype=dtype, count=n)
    return {name: points[name].astype(points[name].dtype.newbyteorder("="), copy=True) for name in names}
