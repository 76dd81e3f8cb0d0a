"""The channel schemas: JSON Schema that Foxglove can use, names verbatim, units."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from railcosim.log import RunLogger

VARS = [("y_w[1]", "m"), ("ws[1].y", "rad/s"), ('odd "name"\\', ""), ("v", "m/s")]


def _schemas(path: Path) -> dict[str, tuple[str, str, dict]]:
    """topic -> (message encoding, schema encoding, schema) from the file's summary."""
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    out = {}
    for ch in summary.channels.values():
        sc = summary.schemas[ch.schema_id]
        out[ch.topic] = (ch.message_encoding, sc.encoding, json.loads(sc.data))
    return out


@pytest.fixture()
def logged(tmp_path: Path, encoder: str) -> Path:
    path = tmp_path / "run.mcap"
    with RunLogger(path, scenario_text="", scenario_name="s", encoder=encoder) as log:
        h = log.add_channel("vehicle", VARS)
        m = log.add_master_channel([("h", "s"), ("iterations", "1")])
        log.log(h, 0.5, np.array([0.001, -2.0, 3.0, 20.0]))
        log.log(m, 0.5, np.array([1e-3, 2.0]))
    return path


def test_schema_lists_variables_verbatim_with_units(logged: Path) -> None:
    schemas = _schemas(logged)
    msg_enc, schema_enc, schema = schemas["/fmu/vehicle"]
    assert (msg_enc, schema_enc) == ("json", "jsonschema")
    assert schema["type"] == "object"
    props = schema["properties"]
    assert list(props) == ["t", *(n for n, _ in VARS)]
    assert props["t"] == {"type": "number", "description": "simulation time [s]"}
    assert props["y_w[1]"] == {"type": "number", "description": "[m]"}
    assert props["ws[1].y"]["description"] == "[rad/s]"
    # Foxglove's JSON Schema support wants a single type per field, no ["number", "null"]
    assert all(p["type"] == "number" for p in props.values())
    master = schemas["/master"][2]["properties"]
    assert list(master) == ["t", "h", "iterations", "wall_s"]
    assert master["wall_s"]["description"] == "[s]"


def test_schema_is_valid_json_schema_and_messages_conform(logged: Path) -> None:
    jsonschema = pytest.importorskip(
        "jsonschema", reason="jsonschema (optional) validates the channel schemas when installed"
    )
    schemas = _schemas(logged)
    with open(logged, "rb") as f:
        messages = [(c.topic, json.loads(m.data)) for _s, c, m in make_reader(f).iter_messages()]
    assert len(messages) == 2
    for topic, body in messages:
        schema = schemas[topic][2]
        jsonschema.Draft202012Validator.check_schema(schema)
        jsonschema.Draft202012Validator(schema).validate(body)
    vehicle = dict(messages)["/fmu/vehicle"]
    assert vehicle == {"t": 0.5, "y_w[1]": 0.001, "ws[1].y": -2.0, 'odd "name"\\': 3.0, "v": 20.0}
