"""sagmill.sweep_run is sag_sweep run in-process: the same folder, the same tables."""
import numpy as np
import pytest

import sagmill
from conftest import SOURCE_DIR, read_json, run_app

DATA = SOURCE_DIR / "tests" / "integration" / "data"


@pytest.fixture(scope="module")
def tiny_sweep(tmp_path_factory):
    """The integration tests' small sweep cut to 2 cases × 3 speeds (seconds to run)."""
    d = tmp_path_factory.mktemp("sweep")
    text = (DATA / "sweep-small.toml").read_text()
    text = text.replace('"sweep-small-dem.toml"', f'"{DATA / "sweep-small-dem.toml"}"')
    text = text.replace("values = [36.0, 40.0]", "values = [40.0]")
    text = text.replace("from = 3.0\nto = 4.2\nstep = 0.3", "from = 3.0\nto = 3.6\nstep = 0.3")
    text = text.replace("spinup_s = 0.8\ntransient_s = 0.2\naverage_s = 0.4",
                        "spinup_s = 0.3\ntransient_s = 0.1\naverage_s = 0.2")
    cfg = d / "tiny.toml"
    cfg.write_text(text)
    return cfg


def test_plan_lists_the_cases(tiny_sweep):
    p = sagmill.sweep_plan(str(tiny_sweep))
    assert [c["key"] for c in p["cases"]] == ["size_mm=40,number=200", "size_mm=40,number=260"]
    assert p["speeds_rad_s"] == pytest.approx([3.0, 3.3, 3.6])
    assert p["strategy"] == "ladder"
    assert sagmill.sweep_plan(str(tiny_sweep), strategy="grid")["strategy"] == "grid"


def test_sweep_run_writes_the_apps_folder_bit_for_bit(tiny_sweep, tmp_path):
    run_app("sag_sweep", "run", tiny_sweep, "--out", tmp_path / "app", "--quiet", "--no-plots",
            "--threads", 1)
    seen = []
    r = sagmill.sweep_run(str(tiny_sweep), str(tmp_path / "py"), jobs=2, threads=1,
                          on_case=lambda key, status, done, total: seen.append((key, total)))
    assert r["run"] == 2 and not r["interrupted"]
    assert sorted(seen) == [("size_mm=40,number=200", 2), ("size_mm=40,number=260", 2)]
    for name in ["optimal_speeds.csv", "nz_curves.csv"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "app" / name).read_bytes()
    assert read_json(tmp_path / "py" / "plan.json")["cases"] == \
        read_json(tmp_path / "app" / "plan.json")["cases"]
    # The app reads the Python folder as its own.
    status = run_app("sag_sweep", "status", tmp_path / "py", "--json").stdout
    assert '"recorded": 2' in status
    assert r["status"]["totals"]["recorded"] == 2
    t = r["tables"]["optimal_speeds"]
    assert isinstance(t["optimal_speed_rad_s"], np.ndarray)
    np.testing.assert_array_equal(t["number"], [200, 260])
    assert t["number"].dtype == np.int64
    # The seeds are uint64 (beyond float64's integers): exact, as the journal has them.
    plan = sagmill.sweep_plan(str(tiny_sweep))
    assert [int(s) for s in t["seed"]] == [c["seed"] for c in plan["cases"]]
    assert t["status"] == sagmill.sweep_tables(str(tmp_path / "app"))["optimal_speeds"]["status"]
    # pandas only when installed: DataFrames then, else the same dict of columns.
    framed = sagmill.sweep_tables(str(tmp_path / "py"), pandas=True)["optimal_speeds"]
    try:
        import pandas  # noqa: F401
        assert list(framed["number"]) == [200, 260]
    except ImportError:
        assert isinstance(framed, dict) and framed.keys() == t.keys()
    # Run again: everything is done, nothing runs.
    again = sagmill.sweep_run(str(tiny_sweep), str(tmp_path / "py"))
    assert again["already_done"] == 2 and again["run"] == 0


def test_bad_sweep_input_raises(tiny_sweep, tmp_path):
    with pytest.raises(sagmill.InputError, match="strategy"):
        sagmill.sweep_plan(str(tiny_sweep), strategy="random")
    bad = tmp_path / "bad.toml"
    bad.write_text(tiny_sweep.read_text().replace("seed = 5", "seed = 5\nsede = 6"))
    with pytest.raises(sagmill.InputError, match="sede"):
        sagmill.sweep_plan(str(bad))
    with pytest.raises(sagmill.InputError, match="jobs"):
        sagmill.sweep_run(str(tiny_sweep), str(tmp_path / "j"), jobs=0)
