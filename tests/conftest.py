"""Shared fixtures: parameter sets and their numeric models, built once per session."""

from __future__ import annotations

from pathlib import Path

import pytest

import mozzi
from mozzi.dynamics import NumericModel, build_model

ROOT = Path(__file__).resolve().parents[1]
PARAMS = ROOT / "params"


@pytest.fixture(scope="session")
def root() -> Path:
    """Project root."""
    return ROOT


def _model(name: str) -> NumericModel:
    return build_model(mozzi.load_parameters(PARAMS / f"{name}.yaml"))


@pytest.fixture(scope="session")
def sel2004() -> NumericModel:
    """Numeric model of the SEL2004 Suzuki GSX-R1000 set."""
    return _model("sel2004")


@pytest.fixture(scope="session")
def sel2004_locked_rider() -> NumericModel:
    """SEL2004 with the rider's lean joint locked (the rigid-rider machine)."""
    overlay = PARAMS / "variants" / "sel2004_locked_rider.yaml"
    return build_model(mozzi.load_parameters(PARAMS / "sel2004.yaml", overlay))


@pytest.fixture(scope="session")
def paper250() -> NumericModel:
    """Numeric model of the paper-like 250cc set."""
    return _model("paper250")


@pytest.fixture(scope="session")
def benchmark_limit() -> NumericModel:
    """Numeric model of the benchmark bicycle in the rigid-tyre limit."""
    return _model("benchmark_limit")
