"""Shared paths of the Python tests. The FMUs come from scripts/build-fmus (target/fmu), or
from TOUCHDOWN_FMU_DIR."""
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("TOUCHDOWN_FMU_DIR", ROOT / "target" / "fmu"))
SCENARIOS = ROOT / "scenarios"
sys.path.insert(0, str(Path(__file__).resolve().parent))


def pytest_sessionstart(session):
    missing = [n for n in ("RotorTdb.fmu", "OrbitIdentifier.fmu") if not (FMU_DIR / n).exists()]
    if missing:
        pytest.exit(f"missing {', '.join(missing)} in {FMU_DIR}: run scripts/build-fmus first", returncode=2)
