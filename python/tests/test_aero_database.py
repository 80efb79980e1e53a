# aerofit.AeroDatabase: a database file loaded, evaluated, saved, and passed in place
# of a path (as the YAML and tables the writer would write, read from memory), and a
# fit's fitted database and states given to replay without a folder.
import math

import numpy as np
import pytest

import aerofit
from conftest import CASES

CASE = CASES / "capsule_range" / "capsule_range.yaml"
TRUTH_DB = CASES / "capsule_range" / "truth" / "capsule.aero.yaml"
TABLE_DB = CASES / "capsule_descent" / "truth" / "capsule_descent.aero.yaml"


def test_load_gives_the_files_curves_and_reference():
    db = aerofit.AeroDatabase.load(TRUTH_DB)
    assert db.name == "capsule-70deg-synthetic"
    assert db.static_model == "axisymmetric"
    assert db.coefficients[:4] == ["C_A_T", "C_N_T", "C_l0_T", "C_m0_T"]
    assert "C_m_q_plus_alpha_dot" in db.coefficients and "C_A" not in db.coefficients
    ref = db.reference
    assert ref["length_m"] == 0.025 and ref["area_m2"] == 4.908738521234052e-4
    assert ref["rate_nondim"] == "D/2V"
    assert ref["centre_of_mass_m"] == {"xi_m": 0.0, "eta_m": 0.0, "zeta_m": 0.00025}
    assert "capsule-70deg-synthetic" in repr(db) and "axisymmetric" in repr(db)


def test_evaluate_follows_the_curves_and_broadcasts():
    db = aerofit.AeroDatabase.load(str(TRUTH_DB))
    a = math.radians(5.0)
    # C_m0_T = -0.40 a + 0.50 a^3 of alpha_T, here from alpha alone.
    assert db.evaluate("C_m0_T", alpha_deg=5.0) == pytest.approx(-0.40 * a + 0.50 * a**3, rel=1e-14)
    assert isinstance(db.evaluate("C_lp"), float) and db.evaluate("C_lp") == -0.01
    # alpha_T from alpha and beta: acos(cos(alpha) cos(beta)).
    t = math.acos(math.cos(math.radians(3.0)) * math.cos(math.radians(4.0)))
    assert db.evaluate("C_N_T", alpha_deg=3.0, beta_deg=4.0) == pytest.approx(0.10 * t, rel=1e-12)
    assert db.evaluate("C_N_T", alpha_t_deg=5.0, alpha_deg=40.0) == pytest.approx(0.10 * a, rel=1e-14)
    alpha = np.linspace(0.0, 10.0, 11)
    v = db.evaluate("C_m_q_plus_alpha_dot", alpha_deg=alpha, mach=np.array([[2.0], [3.0]]))
    r = np.radians(alpha)
    assert v.shape == (2, 11)
    np.testing.assert_allclose(v[1], 0.30 - 25.0 * r**2, rtol=1e-13, atol=1e-15)
    with pytest.raises(aerofit.InputError) as e:
        db.evaluate("C_A", alpha_deg=1.0)
    assert e.value.key == "coefficient" and "C_A_T" in e.value.message


def test_a_table_database_round_trips_through_memory_and_a_file(tmp_path):
    db = aerofit.AeroDatabase.load(TABLE_DB)
    mach = np.linspace(0.6, 3.5, 7)
    want = db.evaluate("C_N_T", alpha_t_deg=8.0, mach=mach)
    # Passed as an argument it is its YAML and CSV tables, read from memory.
    again = aerofit.AeroDatabase.load(db)
    np.testing.assert_array_equal(again.evaluate("C_N_T", alpha_t_deg=8.0, mach=mach), want)
    db.save(tmp_path / "copy.aero.yaml")
    assert (tmp_path / "copy.aero.C_N_T.csv").exists()
    saved = aerofit.AeroDatabase.load(tmp_path / "copy.aero.yaml")
    np.testing.assert_array_equal(saved.evaluate("C_N_T", alpha_t_deg=8.0, mach=mach), want)
    assert saved.to_yaml().replace("copy.aero.", "aero.") == db.to_yaml()


def test_save_refuses_to_replace_the_file_it_was_loaded_from(tmp_path):
    path = tmp_path / "capsule.aero.yaml"
    path.write_text(TRUTH_DB.read_text())
    db = aerofit.AeroDatabase.load(path)
    with pytest.raises(aerofit.InputError) as e:
        db.save(path)
    assert e.value.key == "path"
    assert path.read_text() == TRUTH_DB.read_text()


def test_load_keeps_the_readers_errors(tmp_path):
    bad = tmp_path / "bad.aero.yaml"
    bad.write_text(TRUTH_DB.read_text().replace("length_m: 0.025", "length_m: -1"))
    with pytest.raises(aerofit.InputError) as e:
        aerofit.AeroDatabase.load(bad)
    assert e.value.file == str(bad) and e.value.line > 0 and "length_m" in e.value.key


def test_a_database_object_is_taken_where_a_path_is():
    db = aerofit.AeroDatabase.load(TRUTH_DB)
    a, b = aerofit.validate(CASE, db), aerofit.validate(CASE, TRUTH_DB)
    assert a.consistent and a.residuals_csv() == b.residuals_csv()


def test_a_fits_database_and_states_replay_without_a_folder(default_fit, tmp_path):
    db = default_fit.database
    assert isinstance(db, aerofit.AeroDatabase) and db.name.endswith("-fit")
    default_fit.write(tmp_path)
    on_disk = aerofit.replay(CASE, tmp_path / "fitted.aero.yaml")
    in_memory = aerofit.replay(CASE, db, states=default_fit.fitted_states)
    assert in_memory.residuals_csv() == on_disk.residuals_csv()
    assert in_memory.chi_square == on_disk.chi_square
    written = aerofit.AeroDatabase.load(tmp_path / "fitted.aero.yaml")
    for key in db.coefficients:
        assert db.evaluate(key, alpha_deg=4.0, mach=2.5) == written.evaluate(key, alpha_deg=4.0, mach=2.5)


def test_replay_of_a_database_object_needs_its_states(tmp_path, monkeypatch):
    # No folder to find fitted_states.yaml in: not the current directory's.
    monkeypatch.chdir(tmp_path)
    (tmp_path / "fitted_states.yaml").write_text("not these\n")
    with pytest.raises(aerofit.InputError) as e:
        aerofit.replay(CASE, aerofit.AeroDatabase.load(TRUTH_DB))
    assert e.value.key == "states" and "states=" in e.value.message
