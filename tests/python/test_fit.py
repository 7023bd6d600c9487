"""sagmill.fit and sagmill.predict are sag_fit's: the same model file, the same numbers."""
import csv
import json

import numpy as np
import pytest

import sagmill
from conftest import SOURCE_DIR, read_json, run_app

DATA = SOURCE_DIR / "tests" / "rsm" / "data" / "eq13-synthetic.csv"
FACTORS = ["size_mm", "number"]


def strip(model):
    """The model file without what names its maker (provenance, command line)."""
    model = dict(model)
    model.pop("generator", None)
    model.pop("command", None)
    return model


@pytest.fixture(scope="module")
def app_model(tmp_path_factory):
    out = tmp_path_factory.mktemp("fit") / "model.json"
    run_app("sag_fit", "fit", DATA, "--factors", ",".join(FACTORS), "--response", "v_op_rad_s",
            "--out", out)
    return out


def test_fit_equals_sag_fit_bit_for_bit(app_model):
    f = sagmill.fit(str(DATA), FACTORS, "v_op_rad_s")
    assert strip(f.model) == strip(read_json(app_model))
    assert "ANOVA" in f.report or "Source" in f.report


def test_a_dict_of_columns_is_the_same_fit(app_model):
    with open(DATA) as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    # Numbers as floats; the status column and the empty cells of failed runs as text.
    cols = FACTORS + ["v_op_rad_s", "status"]
    data = {k: [float(r[k]) if k != "status" and r[k] != "" else r[k] for r in rows]
            for k in cols}
    f = sagmill.fit(data, FACTORS, "v_op_rad_s")
    assert f.model["source"] == "<dict>"
    expected = strip(read_json(app_model))
    expected["source"] = "<dict>"
    assert strip(f.model) == expected


def test_anova_and_canonical_are_data():
    f = sagmill.fit(str(DATA), FACTORS, "v_op_rad_s")
    a = f.anova
    terms = [r["key"] for r in a["terms"]]
    assert "size_mm" in terms and "number" in terms
    total = a["cor_total"]
    assert total["ss"] == pytest.approx(a["model"]["ss"] + a["residual"]["ss"], rel=1e-9)
    assert total["df"] == a["model"]["df"] + a["residual"]["df"]
    assert 0.0 < f.statistics["r2"] <= 1.0
    c = f.canonical
    assert c["eigenvalues"].shape == (2,) and c["eigenvectors"].shape == (2, 2)
    # B's eigen-decomposition: B v = λ v.
    np.testing.assert_allclose(c["b"] @ c["eigenvectors"], c["eigenvectors"] * c["eigenvalues"],
                               atol=1e-12)
    assert f.fitted.shape == f.residuals.shape


def test_predict_equals_sag_fit_predict(app_model):
    r = run_app("sag_fit", "predict", "--model", app_model, "--set", "size_mm=70,number=10000",
                "--json")
    expected = json.loads(r.stdout)
    got = sagmill.predict(str(app_model), {"size_mm": 70.0, "number": 10000.0})
    assert got["value"] == expected["value"]
    assert got["interval"]["ci_low"] == expected["interval"]["ci_low"]
    assert got["interval"]["pi_high"] == expected["interval"]["pi_high"]
    assert got["inside_design_region"] == expected["inside_design_region"]
    f = sagmill.fit(str(DATA), FACTORS, "v_op_rad_s")
    assert f.predict(size_mm=70.0, number=10000.0)["value"] == expected["value"]
    assert sagmill.predict(f.model, {"size_mm": 70.0, "number": 10000.0})["value"] == \
        expected["value"]


def test_bad_inputs_raise_input_error():
    with pytest.raises(sagmill.InputError, match="no_such_column"):
        sagmill.fit(str(DATA), ["size_mm", "no_such_column"], "v_op_rad_s")
    with pytest.raises(sagmill.InputError, match="goal"):
        sagmill.fit(str(DATA), FACTORS, "v_op_rad_s", goal="sideways")
    f = sagmill.fit(str(DATA), FACTORS, "v_op_rad_s")
    with pytest.raises(sagmill.InputError):
        sagmill.predict(f.model, {"size_mm": 70.0})  # a factor missing
