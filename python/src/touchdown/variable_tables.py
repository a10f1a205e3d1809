"""Writes the variable tables of README.md from the two modelDescription.xml files.

    scripts/variable_tables.py          # rewrite the tables in README.md
    scripts/variable_tables.py --check  # exit 1 if README.md is out of date (used by the tests)

The tables sit between `<!-- variables:NAME -->` and `<!-- /variables:NAME -->` markers.
"""
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from .paths import ROOT
UNITS = {"OrbitIdentifier": ROOT / "modelDescription.xml", "RotorTdb": ROOT / "rotor-tdb" / "modelDescription.xml"}


def table(xml: Path) -> str:
    rows = []
    for sv in ET.parse(xml).getroot().find("ModelVariables"):
        ty = sv[0]
        causality = sv.get("causality", "local")
        start = ty.get("start", "")
        rng = ""
        if ty.get("min") is not None or ty.get("max") is not None:
            rng = f"[{ty.get('min', '−∞')}, {ty.get('max', '∞')}]"
        desc = sv.get("description", "").replace("|", "\\|")
        rows.append(f"| `{sv.get('name')}` | {causality} | {ty.tag} | {ty.get('unit', '')} | {start} | {rng} | {desc} |")
    head = "| name | causality | type | unit | start | range | description |\n| --- | --- | --- | --- | --- | --- | --- |"
    return head + "\n" + "\n".join(rows)


def render(readme: str) -> str:
    for name, xml in UNITS.items():
        pat = re.compile(rf"(<!-- variables:{name} -->\n)(?:.*?\n)?(<!-- /variables:{name} -->)", re.S)
        if not pat.search(readme):
            raise SystemExit(f"README.md has no <!-- variables:{name} --> markers")
        readme = pat.sub(lambda m: m.group(1) + table(xml) + "\n" + m.group(2), readme)
    return readme


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    path = ROOT / "README.md"
    text = path.read_text()
    new = render(text)
    if "--check" in argv:
        if new != text:
            print("README.md variable tables are out of date: run scripts/variable_tables.py", file=sys.stderr)
            return 1
        return 0
    path.write_text(new)
    return 0
