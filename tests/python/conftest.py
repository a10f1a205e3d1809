"""The Python tests need the FMUs of scripts/build-fmus (target/fmu, or TOUCHDOWN_FMU_DIR) and
the touchdown package installed by scripts/setup."""
import pytest

from touchdown.paths import FMU_DIR, IDENTIFIER_FMU, PLANT_FMU


def pytest_sessionstart(session):
    missing = [n for n in (PLANT_FMU, IDENTIFIER_FMU) if not (FMU_DIR / n).exists()]
    if missing:
        pytest.exit(f"missing {', '.join(missing)} in {FMU_DIR}: run scripts/build-fmus first", returncode=2)
