"""sagmill.theory is sag_theory's model: the same numbers, bit for bit."""
import json

import pytest

import sagmill
from conftest import run_app


@pytest.mark.parametrize("radius_m,omega_rad_s", [(3.0, 1.2), (0.5, 3.9), (4.1, 0.3)])
def test_theory_equals_sag_theory_json(radius_m, omega_rad_s):
    out = run_app("sag_theory", "--radius", repr(radius_m), "--speed", repr(omega_rad_s), "--json")
    expected = json.loads(out.stdout)
    del expected["generator"]
    got = sagmill.theory(radius_m, omega_rad_s)
    assert got.keys() == expected.keys()
    for k in expected:
        assert got[k] == expected[k], k  # exact: the same doubles through the same JSON


def test_theory_mass_and_gravity_are_arguments():
    base = sagmill.theory(3.0, 1.2)
    heavy = sagmill.theory(3.0, 1.2, mass_kg=2.0 * base["ball_mass_kg"])
    assert heavy["impact_energy_J"] == pytest.approx(2.0 * base["impact_energy_J"], rel=1e-12)
    assert sagmill.theory(3.0, 1.2, gravity_m_s2=9.0)["critical_speed_rad_s"] == pytest.approx(
        (9.0 / 3.0) ** 0.5, rel=1e-12)


@pytest.mark.parametrize("kwargs,key", [({"radius_m": -1.0, "omega_rad_s": 1.0}, "radius_m"),
                                        ({"radius_m": 3.0, "omega_rad_s": 2e3}, "omega_rad_s"),
                                        ({"radius_m": 3.0, "omega_rad_s": 1.0, "mass_kg": 0.0},
                                         "mass_kg")])
def test_bad_arguments_raise_input_error_naming_them(kwargs, key):
    with pytest.raises(sagmill.InputError, match=key) as e:
        sagmill.theory(**kwargs)
    assert isinstance(e.value, ValueError)
    assert "allowed" in str(e.value)


def test_version_is_the_project_version():
    assert sagmill.__version__ == sagmill.provenance()["version"]
