"""Where the repository's files are: the reference scenarios and the FMUs that
scripts/build-fmus builds (target/fmu, or the folder named by TOUCHDOWN_FMU_DIR).

The package is installed from the checkout (editable), so the repository is three levels
above this file. A Dask worker elsewhere needs neither: the client sends it the FMUs and each
point's start values."""
from __future__ import annotations

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
SCENARIOS = ROOT / "scenarios"
FMU_DIR = Path(os.environ.get("TOUCHDOWN_FMU_DIR", ROOT / "target" / "fmu"))
PLANT_FMU = "RotorTdb.fmu"
IDENTIFIER_FMU = "OrbitIdentifier.fmu"
# The Rust co-simulation master (crates/cosim) that scripts/build-fmus builds beside the FMUs'
# build, or the file named by TOUCHDOWN_COSIM.
MASTER_BINARY = "touchdown-cosim"
MASTER = Path(os.environ.get("TOUCHDOWN_COSIM", ROOT / "target" / "release" / MASTER_BINARY))
