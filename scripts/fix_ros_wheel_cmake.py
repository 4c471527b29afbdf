"""Point the ROS wheels' exported CMake targets at this venv's Python and NumPy headers.

The ros-jazzy-* wheels were built in a manylinux container, and their exported
`*__rosidl_generator_py` targets name that container's include directories
(/opt/python/cp311-cp311/...). CMake refuses imported targets whose include
directories do not exist, so building any interface package against them fails
at the generate step.  Rewriting the two paths inside the venv is idempotent,
needs no root and touches nothing outside the venv.  It must run again after a
(force-)reinstall of the wheels; the Makefile runs it after every pip install.

Usage: python fix_ros_wheel_cmake.py <venv prefix>   (exit 1 if a path remains)
"""
import pathlib
import sys
import sysconfig

import numpy

WHEEL_BUILD_PYTHON_INCLUDE = "/opt/python/cp311-cp311/include/python3.11"
WHEEL_BUILD_NUMPY_INCLUDE = "/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include"


def main() -> int:
    prefix = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else sys.prefix)
    replacements = {
        WHEEL_BUILD_NUMPY_INCLUDE: numpy.get_include(),
        WHEEL_BUILD_PYTHON_INCLUDE: sysconfig.get_paths()["include"],
    }
    fixed = 0
    remaining = []
    for path in (prefix / "share").rglob("*.cmake"):
        text = path.read_text()
        if "/opt/python/" not in text:
            continue
        new = text
        for old, real in replacements.items():  # numpy first: it contains the other as no prefix, order is explicit
            new = new.replace(old, real)
        if new != text:
            path.write_text(new)
            fixed += 1
        if "/opt/python/" in new:
            remaining.append(str(path))
    print(f"fix_ros_wheel_cmake: rewrote {fixed} file(s) under {prefix / 'share'}")
    if remaining:
        print("fix_ros_wheel_cmake: wheel build paths remain in:\n  " + "\n  ".join(remaining), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
