"""sagmill.control is sag_control run: the same metrics, and the traces as numpy arrays."""
import json

import numpy as np
import pytest

import sagmill
from conftest import DATA_DIR, run_app

SCENARIO = DATA_DIR / "scenarios" / "paper-start.toml"
DURATION_S = 0.5


def test_control_metrics_equal_sag_control_bit_for_bit():
    r = run_app("sag_control", "run", SCENARIO, "--json", "--duration", DURATION_S)
    expected = {run["controller"]: run for run in json.loads(r.stdout)["runs"]}
    runs = sagmill.control(str(SCENARIO), duration_s=DURATION_S)
    assert [x["controller"] for x in runs] == list(expected)
    for run in runs:
        e = expected[run["controller"]]
        assert run["samples"] == e["samples"]
        for k, v in run["metrics"].items():
            assert e[k] == v, (run["controller"], k)


def test_traces_are_numpy_arrays_of_every_sample():
    runs = sagmill.control(str(SCENARIO), controller="improved", duration_s=DURATION_S)
    assert len(runs) == 1
    tr = runs[0]["trace"]
    t = tr["t_s"]
    assert isinstance(t, np.ndarray) and t.dtype == np.float64
    assert len(t) == runs[0]["samples"] + 1 or len(t) == runs[0]["samples"]
    assert t[-1] == pytest.approx(DURATION_S, rel=1e-9)
    assert np.all(np.diff(t) > 0)
    for k, v in tr.items():
        assert v.shape == t.shape, k
        assert v.flags.owndata is False  # the simulation's own vectors, not copied
    bounded = sagmill.control(str(SCENARIO), controller="improved", duration_s=DURATION_S,
                              max_trace_rows=10)[0]
    assert len(bounded["trace"]["t_s"]) <= 10
    assert bounded["trace"]["t_s"][-1] == t[-1]
    assert bounded["metrics"] == runs[0]["metrics"]


def test_bad_scenario_keys_raise(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(SCENARIO.read_text() + "\n[bogus_section]\nx = 1\n")
    model = str(DATA_DIR / "models" / "paper-eq13.json")
    with pytest.raises(sagmill.InputError, match="bogus_section"):
        sagmill.control(str(bad), model=model)
    with pytest.raises(sagmill.InputError):
        sagmill.control(str(SCENARIO), controller="no_such_controller")
