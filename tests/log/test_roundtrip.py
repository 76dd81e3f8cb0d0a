"""Round trip of channels, master channel, decimation, metadata and attachments."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from railcosim.log import LogError, RunLogger, read_channel, read_run

VEH = [("y_w[1]", "m"), ("ws[1].y", "rad/s"), ("F%x", "N")]
TRAC = [("tau", "N.m"), ("P_el", "W")]
MASTER = [("h", "s"), ("residual_max", "W"), ("iterations", "1")]
SCENARIO = "name: curve_r300\nvehicle: {v: 20.0}\n"
SSD = '<?xml version="1.0"?>\n<ssd:SystemStructureDescription name="s"/>\n'
N_STEPS = 10
DT = 0.01


def veh_values(k: int) -> np.ndarray:
    v = np.array([1e-3 * k + 1 / 3, -2.5e-7 * k, 1e300 * k], dtype=np.float64)
    if k == 6:
        v[1] = np.nan
    if k == 9:
        v[0] = np.inf
        v[2] = -np.inf
    return v


def trac_values(k: int) -> np.ndarray:
    return np.array([100.0 + k, math.pi * k], dtype=np.float64)


def master_values(k: int) -> np.ndarray:
    return np.array([DT, 1e-9 * k, float(k % 3)], dtype=np.float64)


def write_run(path: Path, encoder: str, **kw: object) -> None:
    with RunLogger(
        path,
        scenario_text=SCENARIO,
        scenario_name="curve_r300",
        ssd_text=SSD,
        metadata={"fmu.vehicle.guid": "{1234}", "fmu.vehicle.sha256": "ab" * 32},
        decimation=3,
        encoder=encoder,
        **kw,  # type: ignore[arg-type]
    ) as log:
        veh = log.add_channel("vehicle", VEH)
        trac = log.add_channel("traction", TRAC, decimation=1)
        master = log.add_master_channel(MASTER)
        for k in range(N_STEPS):
            t = k * DT
            log.log(veh, t, veh_values(k))
            log.log(trac, t, trac_values(k))
            log.log(master, t, master_values(k))
        assert (veh.written, trac.written, master.written) == (4, 10, 4)
        assert veh.nonfinite == 3
        assert veh.first_nonfinite == (6 * DT, "ws[1].y")


def test_channels_decimation_and_exact_values(
    tmp_path: Path, encoder: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    if encoder == "stdlib":  # read with the standard library's parser too
        import railcosim.log.reader as reader

        monkeypatch.setattr(reader, "_loads", json.loads)
    path = tmp_path / "run.mcap"
    write_run(path, encoder)
    run = read_run(path)
    assert run.complete and run.truncated is None and run.status == "ok"
    assert sorted(run.channels) == ["/fmu/traction", "/fmu/vehicle", "/master"]

    veh = run.channels["/fmu/vehicle"]
    kept = [0, 3, 6, 9]  # every 3rd call, starting with the first
    assert list(veh.columns) == [n for n, _ in VEH]
    assert veh.index.name == "t"
    assert veh.index.tolist() == [k * DT for k in kept]  # exact floats
    expected = np.array([veh_values(k) for k in kept])
    expected[~np.isfinite(expected)] = np.nan  # NaN and +-Inf come back as NaN
    np.testing.assert_array_equal(veh.to_numpy(), expected)  # bit-exact, NaN == NaN

    trac = run.channels["/fmu/traction"]
    assert trac.index.tolist() == [k * DT for k in range(N_STEPS)]
    np.testing.assert_array_equal(trac.to_numpy(), [trac_values(k) for k in range(N_STEPS)])

    master = run.channels["/master"]
    assert list(master.columns) == ["h", "residual_max", "iterations", "wall_s"]
    np.testing.assert_array_equal(
        master[["h", "residual_max", "iterations"]].to_numpy(),
        [master_values(k) for k in kept],
    )
    wall = master["wall_s"].to_numpy()
    assert np.all(wall >= 0) and np.all(np.diff(wall) >= 0)

    assert run.units["/fmu/vehicle"] == dict(VEH)
    assert run.units["/master"]["wall_s"] == "s"

    status = run.metadata["run_status"]
    assert status["/fmu/vehicle.messages"] == "4"
    assert status["/fmu/vehicle.nonfinite"] == "3"
    assert status["/fmu/vehicle.first_nonfinite"] == f"ws[1].y at t={6 * DT!r} s"
    assert status["/fmu/traction.nonfinite"] == "0"


def test_log_time_is_simulation_time_in_ns(tmp_path: Path, encoder: str) -> None:
    path = tmp_path / "run.mcap"
    write_run(path, encoder)
    with open(path, "rb") as f:
        reader = make_reader(f)
        topics = {c.id: c.topic for c in reader.get_summary().channels.values()}
        seen: dict[str, list[tuple[int, int, int]]] = {}
        for _schema, channel, msg in reader.iter_messages():
            body = json.loads(msg.data)
            assert msg.log_time == msg.publish_time == round(body["t"] * 1e9)
            seen.setdefault(channel.topic, []).append((msg.log_time, msg.sequence, 0))
    assert sorted(topics.values()) == sorted(seen)
    assert [lt for lt, _, _ in seen["/fmu/vehicle"]] == [0, 30_000_000, 60_000_000, 90_000_000]
    assert [seq for _, seq, _ in seen["/fmu/traction"]] == list(range(N_STEPS))


def test_read_channel_and_decimate(tmp_path: Path, encoder: str) -> None:
    path = tmp_path / "run.mcap"
    write_run(path, encoder)
    full = read_channel(path, "/fmu/traction")
    assert len(full) == N_STEPS
    every4 = read_channel(path, "/fmu/traction", decimate=4)
    assert every4.index.tolist() == [k * DT for k in (0, 4, 8)]
    np.testing.assert_array_equal(every4.to_numpy(), full.to_numpy()[::4])
    assert len(read_run(path, decimate=2).channels["/fmu/vehicle"]) == 2


def test_metadata_and_attachments(tmp_path: Path, encoder: str) -> None:
    path = tmp_path / "run.mcap"
    write_run(path, encoder)
    run = read_run(path)
    info = run.metadata["run"]
    assert info["scenario_name"] == "curve_r300"
    assert info["fmu.vehicle.guid"] == "{1234}"
    assert info["fmu.vehicle.sha256"] == "ab" * 32
    assert info["decimation"] == "3"
    assert info["encoder"] == encoder
    assert info["start_time_utc"].endswith("+00:00")
    versions = run.metadata["versions"]
    from railcosim import __version__

    assert versions["railcosim"] == __version__
    for pkg in ("fmpy", "mcap", "numpy", "python"):
        assert versions[pkg] and versions[pkg] != "not installed"
    assert run.metadata["run_status"]["status"] == "ok"
    assert run.metadata["run_status"]["error"] == ""

    assert run.attachments == {
        "scenario.yaml": SCENARIO.encode(),
        "system.ssd": SSD.encode(),
    }
    assert run.attachment_media_types == {
        "scenario.yaml": "application/yaml",
        "system.ssd": "application/xml",
    }


def test_exception_in_with_block_records_error(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    with (
        pytest.raises(RuntimeError, match="fmi2Error"),
        RunLogger(path, scenario_text="x: 1\n", scenario_name="s", metadata={}) as log,
    ):
        h = log.add_channel("vehicle", [("v", "m/s")])
        log.log(h, 0.0, np.array([1.0]))
        raise RuntimeError("vehicle.doStep returned fmi2Error at t=0.5 s")
    run = read_run(path)
    assert run.complete
    assert run.status == "error"
    assert "fmi2Error" in run.metadata["run_status"]["error"]
    assert "system.ssd" not in run.attachments  # ssd_text=None
    assert run.channels["/fmu/vehicle"]["v"].tolist() == [1.0]


def test_explicit_close_status_and_extra_attachment(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    log = RunLogger(path, scenario_text="", scenario_name="s", compression="lz4")
    h = log.add_channel("a", [("x", "")])
    for k in range(5):
        log.log(h, float(k), [float(k)])  # a plain list works too
    log.add_attachment("summary.json", b'{"ok": true}', "application/json")
    log.close("aborted", "stopped by the user")
    log.close("ok")  # second close does nothing
    run = read_run(path)
    assert run.status == "aborted"
    assert run.metadata["run_status"]["error"] == "stopped by the user"
    assert run.attachments["summary.json"] == b'{"ok": true}'
    assert run.channels["/fmu/a"]["x"].tolist() == [0.0, 1.0, 2.0, 3.0, 4.0]
    assert run.units["/fmu/a"] == {"x": "1"}  # no unit declared: dimensionless


def test_channel_without_messages_has_columns(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    with RunLogger(path, scenario_text="", scenario_name="s") as log:
        log.add_channel("idle", [("a[1]", "m"), ("b", "s")])
    df = read_channel(path, "/fmu/idle")
    assert list(df.columns) == ["a[1]", "b"] and len(df) == 0


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_compressions(tmp_path: Path, compression: str) -> None:
    path = tmp_path / "run.mcap"
    with RunLogger(path, scenario_text="", scenario_name="s", compression=compression) as log:
        h = log.add_channel("a", [("x", "m")])
        for k in range(100):
            log.log(h, k * 0.1, np.array([k * 0.5]))
    with open(path, "rb") as f:
        chunks = list(make_reader(f).get_summary().chunk_indexes)
    assert {c.compression for c in chunks} == {"" if compression == "none" else compression}
    assert read_channel(path, "/fmu/a")["x"].tolist() == [k * 0.5 for k in range(100)]


def test_log_errors_name_file_and_channel(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    log = RunLogger(path, scenario_text="", scenario_name="s")
    h = log.add_channel("vehicle", [("v", "m/s"), ("y_w[1]", "m")])
    m = log.add_master_channel([("h", "s")])
    with pytest.raises(
        LogError, match=r"run\.mcap: /fmu/vehicle: expected 2 values \(v, y_w\[1\]\), got 3"
    ):
        log.log(h, 0.0, np.zeros(3))
    with pytest.raises(LogError, match=r"/master: expected 1 values \(h\), got 2"):
        log.log(m, 0.0, np.zeros(2))
    with pytest.raises(LogError, match=r"/fmu/vehicle: simulation time is nan"):
        log.log(h, float("nan"), np.zeros(2))
    with pytest.raises(
        LogError, match=r"/fmu/vehicle: simulation time must be a number of seconds >= 0"
    ):
        log.log(h, -1.0, np.zeros(2))
    with pytest.raises(LogError, match="already added"):
        log.add_channel("vehicle", [("v", "m/s")])
    with pytest.raises(LogError, match=r"variable 'v' is listed twice"):
        log.add_channel("x", [("v", "m/s"), ("v", "m")])
    with pytest.raises(LogError, match=r"'t' is reserved"):
        log.add_channel("x", [("t", "s")])
    with pytest.raises(LogError, match=r"'wall_s' is added by the logger"):
        log.add_master_channel([("wall_s", "s")])
    with pytest.raises(LogError, match=r"unit must be a string"):
        log.add_channel("z", [("a", None)])  # type: ignore[list-item]
    log.close()
    with pytest.raises(LogError, match="closed"):
        log.log(h, 1.0, np.zeros(2))
    with pytest.raises(LogError, match="closed"):
        log.add_channel("late", [("a", "")])


def test_constructor_errors(tmp_path: Path) -> None:
    p = tmp_path / "r.mcap"
    with pytest.raises(LogError, match=r"r\.mcap: decimation must be an integer >= 1, got 0"):
        RunLogger(p, scenario_text="", scenario_name="s", decimation=0)
    with pytest.raises(LogError, match=r"compression must be one of \['lz4', 'none', 'zstd'\]"):
        RunLogger(p, scenario_text="", scenario_name="s", compression="gzip")
    with pytest.raises(
        LogError, match=r"metadata entry 'fmu.guid': keys and values must be strings"
    ):
        RunLogger(p, scenario_text="", scenario_name="s", metadata={"fmu.guid": 3})  # type: ignore[dict-item]
    with pytest.raises(LogError, match=r"metadata keys \['decimation'\] are reserved"):
        RunLogger(p, scenario_text="", scenario_name="s", metadata={"decimation": "2"})
    with pytest.raises(LogError, match=r"nonexistent.*cannot create the run log"):
        RunLogger(tmp_path / "nonexistent" / "r.mcap", scenario_text="", scenario_name="s")


def test_flush_and_flush_interval_close_chunks(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    with RunLogger(path, scenario_text="", scenario_name="s", flush_interval=1e-9) as log:
        h = log.add_channel("a", [("x", "m")])
        for k in range(5):
            log.log(h, k * 0.1, np.array([float(k)]))  # each write is older than 1 ns
        log.flush(fsync=True)  # nothing open: no empty chunk
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert len(summary.chunk_indexes) == 5
    assert summary.statistics.message_count == 5


def test_due_tells_which_call_is_written(tmp_path: Path) -> None:
    from railcosim.log import RunLogger, read_run

    with RunLogger(
        tmp_path / "d.mcap", scenario_text="x: 1\n", scenario_name="d", decimation=3
    ) as log:
        ch = log.add_channel("a", [("x", "m")])
        pattern = []
        for k in range(7):
            pattern.append(ch.due)
            log.log(ch, 0.1 * k, [float(k)])
    assert pattern == [True, False, False, True, False, False, True]
    assert list(read_run(tmp_path / "d.mcap").channels["/fmu/a"]["x"]) == [0.0, 3.0, 6.0]
