import json
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def mpmath_cases():
    """The committed 40/55-digit mpmath arbiter cases (references/mie/mpmath.json)."""
    with open(ROOT / "references" / "mie" / "mpmath.json") as f:
        return json.load(f)["cases"]
