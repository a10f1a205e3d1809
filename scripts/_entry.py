"""What the Python commands in scripts/ share: each runs the `main` of a module of the
touchdown package (python/src/touchdown), under the project's venv (.venv, made by
scripts/setup with the package installed) whatever Python starts it."""
from __future__ import annotations

import importlib
import os
import sys
from pathlib import Path

VENV = Path(__file__).resolve().parent.parent / ".venv"


def run(module: str) -> None:
    try:
        main = importlib.import_module(module).main
    except ModuleNotFoundError as e:
        python = VENV / "bin" / "python"
        if python.exists() and Path(sys.prefix).resolve() != VENV.resolve():
            os.execv(str(python), [str(python), sys.argv[0], *sys.argv[1:]])
        raise SystemExit(f"{Path(sys.argv[0]).name}: needs the touchdown package and the packages of "
                         f"scripts/requirements.txt ({e}): run scripts/setup")
    sys.exit(main())
