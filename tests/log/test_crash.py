"""A run that dies without close() leaves a file readable up to its last completed chunk."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from railcosim.log import read_channel, read_run

CHUNK = 4096
N_FLUSHED = 150  # written before an explicit flush()
N_MORE = 400  # written after it; most land in chunks closed by size


CHILD = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    from railcosim.log import RunLogger

    path, chunk, n1, n2 = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
    log = RunLogger(path, scenario_text="crash: true\\n", scenario_name="crash",
                    ssd_text="<ssd/>", metadata={"fmu.a.guid": "{g}"}, chunk_size=chunk,
                    flush_interval=None)
    h = log.add_channel("a", [("x", "m"), ("y[1]", "m")])
    for k in range(n1 + n2):
        if k == n1:
            log.flush()
        log.log(h, k * 1e-3, np.array([k * 0.25, -k / 7]))
    print(n1 + n2, flush=True)  # everything handed to the logger; nothing flushed since k=n1
    time.sleep(60)              # the parent kills us here: no close(), no summary
    """
)


def expected(k: int) -> list[float]:
    return [k * 0.25, -k / 7]


@pytest.mark.skipif(sys.platform == "win32", reason="uses SIGKILL")
def test_sigkill_leaves_readable_prefix(tmp_path: Path) -> None:
    path = tmp_path / "crashed.mcap"
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    proc = subprocess.Popen(
        [sys.executable, str(script), str(path), str(CHUNK), str(N_FLUSHED), str(N_MORE)],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        line = proc.stdout.readline() if proc.stdout else ""
        assert line.strip() == str(N_FLUSHED + N_MORE), "child did not get to the kill point"
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
    assert proc.returncode == -signal.SIGKILL

    run = read_run(path)
    assert not run.complete  # no footer
    assert run.status is None  # no run_status record
    assert run.metadata["run"]["scenario_name"] == "crash"
    assert run.metadata["run"]["fmu.a.guid"] == "{g}"
    assert run.attachments == {"scenario.yaml": b"crash: true\n", "system.ssd": b"<ssd/>"}

    df = run.channels["/fmu/a"]
    n = len(df)
    # Lower bound: all flushed messages, plus all later ones except those that fit into the
    # one chunk still open at the kill (a chunk closes once it exceeds CHUNK bytes, and each
    # message record is more than 60 bytes: 31 bytes of MCAP framing + > 30 bytes of JSON).
    open_chunk_max = CHUNK // 60 + 1
    assert n >= max(N_FLUSHED, N_FLUSHED + N_MORE - open_chunk_max)
    # (here about 30 messages of the open chunk are lost; "<=" only because a chunk may
    # happen to close exactly with the last message)
    assert n <= N_FLUSHED + N_MORE
    # what is there is exactly the first n messages
    assert df.index.tolist() == [k * 1e-3 for k in range(n)]
    np.testing.assert_array_equal(df.to_numpy(), [expected(k) for k in range(n)])
    assert read_channel(path, "/fmu/a").shape == (n, 2)


def test_file_cut_anywhere_reads_a_prefix(tmp_path: Path) -> None:
    """Cutting a finished file at any byte gives a prefix of the messages, never an error."""
    from railcosim.log import RunLogger

    full = tmp_path / "full.mcap"
    with RunLogger(full, scenario_text="s: 1\n", scenario_name="s", chunk_size=2048) as log:
        h = log.add_channel("a", [("x", "m"), ("y[1]", "m")])
        for k in range(300):
            log.log(h, k * 1e-3, np.array(expected(k)))
    data = full.read_bytes()
    counts = []
    cut = tmp_path / "cut.mcap"
    for size in sorted({*range(8, len(data), max(1, len(data) // 97)), len(data) - 1}):
        cut.write_bytes(data[:size])
        run = read_run(cut)
        assert not run.complete and run.truncated is not None
        df = run.channels.get("/fmu/a")
        n = 0 if df is None else len(df)
        if n:
            assert df.index.tolist() == [k * 1e-3 for k in range(n)]
            np.testing.assert_array_equal(df.to_numpy(), [expected(k) for k in range(n)])
        counts.append(n)
    assert counts == sorted(counts)  # more bytes never mean fewer messages
    assert counts[-1] == 300  # cut inside the summary: all messages are there
    assert read_run(full).complete
