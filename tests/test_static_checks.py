"""Static checks as tests, like the ament linters: ruff over the Python code, and every package.xml well formed."""
import pathlib
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

REPO = pathlib.Path(__file__).resolve().parent.parent
UPSTREAM_PACKAGES = {"simulation_interfaces"}
PACKAGE_XMLS = sorted(REPO.glob("packages/*/package.xml")) + sorted(REPO.glob("msgs_config/*/package.xml"))


def test_ruff_passes_on_our_python():
    ruff = pathlib.Path(sys.prefix) / "bin" / "ruff"
    out = subprocess.run([str(ruff), "check", "--no-cache", "packages", "tests", "scripts", "engine/python",
                          "engine/tests/python", "engine/bench"],
                         cwd=REPO, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.mark.parametrize("package_xml", PACKAGE_XMLS, ids=lambda p: p.parent.name)
def test_package_xml_is_format_3_and_names_its_folder(package_xml):
    root = ET.parse(package_xml).getroot()
    assert root.tag == "package" and root.get("format") == "3"
    name = root.findtext("name")
    assert name == package_xml.parent.name
    if name in UPSTREAM_PACKAGES:  # a standard package built from its published definitions: upstream's name
        assert root.findtext("url[@type='repository']"), f"{package_xml}: name the upstream repository"
    else:
        assert re.fullmatch(r"vtap_[a-z0-9_]+", name), "REP 144: lowercase, underscores, the project prefix"
    for tag in ("version", "description", "maintainer", "license"):
        assert (root.findtext(tag) or "").strip(), f"{package_xml}: <{tag}> is empty"
    build_type = root.find("export/build_type")
    assert build_type is not None and build_type.text in ("ament_python", "ament_cmake")
    if build_type.text == "ament_python":
        setup_py = (package_xml.parent / "setup.py").read_text()
        assert f'package_name = "{name}"' in setup_py
        assert (package_xml.parent / "resource" / name).is_file(), "the ament index marker is missing"
