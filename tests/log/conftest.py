"""Helpers for the run-log tests."""

from __future__ import annotations

import importlib.util

import pytest

ENCODERS = ["stdlib"] + (["orjson"] if importlib.util.find_spec("orjson") else [])


@pytest.fixture(params=ENCODERS)
def encoder(request: pytest.FixtureRequest) -> str:
    """Every message encoder available here (orjson only when installed)."""
    return request.param
