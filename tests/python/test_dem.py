"""sagmill.Mill is sag_dem's run: the same numbers bit for bit, the same errors, the same
checkpoint on Ctrl-C, and particle arrays that are views of the engine's memory."""
import gc
import os
import signal
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import numpy as np
import pytest

import sagmill
from conftest import read_json, run_app

# A short run: 1 s of rotation, the last 0.5 s averaged (steady or not: the same either way).
MAX_TIME_S = 1.0
AVERAGE_S = 0.5
# Everything in summary.json that is a result (not wall time, paths or provenance).
RESULT_KEYS = ["drum", "speed", "fill", "simulation", "steady_state", "probes",
               "charge_state_final"]


@pytest.fixture(scope="module")
def app_run(small_drum, tmp_path_factory):
    out = tmp_path_factory.mktemp("app") / "run"
    run_app("sag_dem", "run", small_drum, "--out", out, "--quiet", "--max-time", MAX_TIME_S,
            "--average", AVERAGE_S, "--threads", 1)
    return out


@pytest.fixture(scope="module")
def py_run(small_drum, tmp_path_factory):
    out = tmp_path_factory.mktemp("py") / "run"
    m = sagmill.Mill(small_drum, out=str(out), max_time_s=MAX_TIME_S, average_s=AVERAGE_S)
    summary = m.run(threads=1)
    return m, summary, out


def test_a_python_run_equals_the_app_run_bit_for_bit(app_run, py_run):
    m, summary, out = py_run
    expected = read_json(app_run / "summary.json")
    written = read_json(out / "summary.json")
    for key in RESULT_KEYS:
        assert summary[key] == expected[key], key  # == on floats: bit for bit
        assert written[key] == expected[key], key
    assert summary["generator"]["config_hash"] == expected["generator"]["config_hash"]
    # The time series (every sample of every probe) byte for byte.
    assert (out / "timeseries.csv").read_bytes() == (app_run / "timeseries.csv").read_bytes()
    assert (out / "snapshot.csv").read_bytes() == (app_run / "snapshot.csv").read_bytes()
    assert m.finished and not m.interrupted
    # Every probe with its standard error.
    for name in ["power_kw", "torque_kn_m", "com_angle_deg", "free_flight_fraction"]:
        assert set(summary["probes"][name]) >= {"mean", "standard_error"}


def test_a_dict_config_is_the_same_run_as_its_file(small_drum, app_run, tmp_path):
    with open(small_drum, "rb") as f:
        config = tomllib.load(f)
    m = sagmill.Mill(config, out=str(tmp_path / "d"), max_time_s=MAX_TIME_S,
                     average_s=AVERAGE_S, base_dir=str(small_drum.parent))
    summary = m.run(threads=1)
    expected = read_json(app_run / "summary.json")
    for key in ["fill", "simulation", "steady_state", "probes", "charge_state_final"]:
        assert summary[key] == expected[key], key


def test_bad_keys_raise_the_apps_input_error(small_drum, tmp_path):
    config = tomllib.loads(small_drum.read_text())
    config["charge"]["ore_count"] = -5
    with pytest.raises(sagmill.InputError, match="ore_count") as e:
        sagmill.Mill(config, out=str(tmp_path / "a"))
    assert isinstance(e.value, ValueError)
    assert not (tmp_path / "a").exists()  # refused before any output
    config["charge"]["ore_count"] = 200
    config["charge"]["ore_colour"] = "red"
    with pytest.raises(sagmill.InputError, match="ore_colour"):
        sagmill.Mill(config, out=str(tmp_path / "b"))
    # The same file gives the app the same message (exit code 2).
    bad = tmp_path / "bad.toml"
    bad.write_text(small_drum.read_text().replace("ore_count = 200", "ore_count = -5"))
    r = run_app("sag_dem", "run", bad, "--out", tmp_path / "c", "--quiet", check=False)
    assert r.returncode == 2
    with pytest.raises(sagmill.InputError) as e:
        sagmill.Mill(str(bad), out=str(tmp_path / "c"))
    assert str(e.value) in r.stderr
    with pytest.raises(sagmill.InputError, match="speed"):
        sagmill.Mill(small_drum, out=str(tmp_path / "d"), speed_rad_s=1e6)
    with pytest.raises(TypeError):
        sagmill.Mill({"charge": {"ore_count": object()}}, out=str(tmp_path / "e"))


def test_the_particle_arrays_are_views_that_keep_the_run_alive(py_run, tmp_path):
    m, summary, out = py_run
    p = m.particles()
    q = m.particles()
    c = m.particles(copy=True)
    n = summary["fill"]["inserted"]
    assert p["x_m"].shape == (n,) and p["x_m"].dtype == np.float64
    assert p["material"].dtype == np.int32 and p["id"].dtype == np.uint64
    assert np.shares_memory(p["x_m"], q["x_m"])  # both views of the engine's array
    assert not np.shares_memory(p["x_m"], c["x_m"])
    assert not p["x_m"].flags.writeable and not p["x_m"].flags.owndata
    for k in p:
        np.testing.assert_array_equal(p[k], c[k])
    # The final state is the one the run wrote (snapshot.csv, x, y, z to 17 digits).
    lines = [ln for ln in (out / "snapshot.csv").read_text().splitlines()
             if not ln.startswith("#")]
    snap = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    np.testing.assert_array_equal(snap[:, 0], c["x_m"])


def test_the_callback_sees_every_sample(small_drum, tmp_path):
    times, seen = [], []
    m = sagmill.Mill(small_drum, out=str(tmp_path / "cb"), max_time_s=0.2, average_s=0.1)

    def sample(t_s):
        times.append(t_s)
        if len(times) == 1:
            seen.append(m.particles())  # inside a run: copies, which the run cannot move

    m.run(callback=sample, threads=1)
    assert len(times) >= 20 and times == sorted(times)
    assert times[-1] == m.time_s  # the last sample too
    assert seen[0]["x_m"].flags.owndata and len(seen[0]["x_m"]) == 200


def test_a_callback_exception_stops_the_run_and_views_block_the_next_run(small_drum, tmp_path):
    class Stop(Exception):
        pass

    def stop(t_s):
        if t_s > 0.05:
            raise Stop()

    m = sagmill.Mill(small_drum, out=str(tmp_path / "cb2"), max_time_s=0.2, average_s=0.1)
    with pytest.raises(Stop):
        m.run(callback=stop, threads=1)
    assert m.interrupted and Path(m.checkpoint_path).exists()
    assert 0.05 < m.time_s < 0.2
    # The engine moves its arrays as it runs: not while a view of them is alive.
    view = m.particles()
    with pytest.raises(RuntimeError, match="views"):
        m.run()
    del view
    gc.collect()
    s = m.run(threads=1)  # goes on in this process
    assert m.finished and s["simulation"]["rotation_time_s"] >= 0.2 - 1e-9
    # A view holds the Mill (its base): with every other reference gone it still reads the
    # engine's memory.
    x = m.particles()["x_m"]
    expected = m.particles(copy=True)["x_m"]
    assert type(x.base).__name__ == "PyCapsule"
    del m
    gc.collect()
    np.testing.assert_array_equal(x, expected)


CHILD = textwrap.dedent("""
    import sys, time, sagmill
    cfg, out, max_time_s, average_s = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    m = sagmill.Mill(cfg, out=out, max_time_s=max_time_s, average_s=average_s)
    said = []
    def cb(t_s):
        if not said:
            said.append(t_s)
            print("sampling", flush=True)
            time.sleep(0.5)  # the SIGINT arrives while the run is under way
    try:
        m.run(callback=cb, threads=1)
    except KeyboardInterrupt:
        print("interrupted at", m.time_s, flush=True)
        sys.exit(3)
    sys.exit(0)
""")


def test_ctrl_c_checkpoints_and_the_checkpoint_resumes_bit_for_bit(small_drum, app_run,
                                                                   tmp_path):
    out = tmp_path / "c"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(small_drum), str(out), str(MAX_TIME_S),
         str(AVERAGE_S)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env=os.environ)
    assert child.stdout.readline().strip() == "sampling"
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=300)
    assert child.returncode == 3, stderr
    assert "interrupted at" in stdout
    assert "interrupted by signal 2" in stderr  # sag_dem's own message
    checkpoint = out / "checkpoint.sgck"
    assert checkpoint.exists()
    partial = read_json(out / "summary.json")
    assert partial["simulation"]["rotation_time_s"] < MAX_TIME_S
    # The report of the checkpoint is of the interrupted state.
    report = sagmill.dem_report(str(checkpoint))
    assert report["simulation"]["steps"] == partial["simulation"]["steps"]
    # Resumed in Python: the uninterrupted app run, bit for bit.
    m = sagmill.Mill.resume(str(checkpoint))
    summary = m.run(threads=1)
    expected = read_json(app_run / "summary.json")
    for key in ["fill", "steady_state", "probes", "charge_state_final"]:
        assert summary[key] == expected[key], key
    assert summary["timings"]["sessions"] == 2
    assert (out / "timeseries.csv").read_bytes() == (app_run / "timeseries.csv").read_bytes()


def test_sag_dem_resumes_a_checkpoint_of_python_bit_for_bit(small_drum, app_run, tmp_path):
    m = sagmill.Mill(small_drum, out=str(tmp_path / "p"), max_time_s=MAX_TIME_S,
                     average_s=AVERAGE_S)

    def stop(t_s):
        if t_s > 0.3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        m.run(callback=stop, threads=1)
    del m
    run_app("sag_dem", "resume", tmp_path / "p" / "checkpoint.sgck", "--quiet", "--threads", 2)
    resumed = read_json(tmp_path / "p" / "summary.json")
    expected = read_json(app_run / "summary.json")
    for key in ["fill", "steady_state", "probes", "charge_state_final"]:
        assert resumed[key] == expected[key], key
    assert resumed["timings"]["sessions"] == 2
    assert (tmp_path / "p" / "timeseries.csv").read_bytes() == \
        (app_run / "timeseries.csv").read_bytes()


def test_threads_are_settable():
    before = sagmill.get_threads()
    sagmill.set_threads(1)
    assert sagmill.get_threads() == 1
    sagmill.set_threads(before)
    with pytest.raises(sagmill.InputError, match="threads"):
        sagmill.set_threads(0)
