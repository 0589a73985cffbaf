"""famvr.Actuator: the force model of core/ over numpy arrays, against the famvr program
(same bits), closed forms and the reference study's published anchors."""

import math

import numpy as np
import pytest

import famvr
from conftest import cli_error, cli_json, source

LATEX = source("data", "latex_fam.json")


@pytest.fixture(scope="module")
def fam():
    return famvr.Actuator.load(LATEX)


def test_force_equals_cli_exactly(fam):
    cli = cli_json("actuator", "--actuator", LATEX, "--pressure-kPa", 600, "--strain", 0.15)
    assert fam.force(600e3, 0.15) == cli["force_N"]
    assert fam.free_strain(600e3) == cli["free_strain"]
    assert fam.volume(0.15) == cli["volume_m3"]
    assert fam.threshold_pressure(0.15) == cli["threshold_pressure_Pa"]


def test_invert_equals_cli_and_round_trips(fam):
    cli = cli_json("actuator", "--actuator", LATEX, "--invert-force-N", 300, "--strain", 0.15, "--units", 3)
    p, ok = fam.invert(300.0, 0.15, 600e3, units=3, return_reachable=True)
    assert p == cli["pressure_Pa"] and bool(ok) == cli["reachable"]
    # Round trip over reachable pressures above the threshold: F(P) inverted gives P back.
    P = np.linspace(fam.threshold_pressure(0.15) + 20e3, 600e3, 50)
    back = fam.invert(fam.force(P, 0.15), 0.15, 600e3)
    np.testing.assert_allclose(back, P, rtol=1e-9)


def test_published_anchors(fam):
    # The reference study (docs/model.md section 3): 371 N blocked force at 600 kPa, 403.7 N for
    # a fully recruited 3-MU bundle at 600 kPa and eps = 0.15 (the engine's model gives 403.9 N).
    assert fam.force(600e3, 0.0) == pytest.approx(371.0, rel=2e-3)
    assert 3 * fam.force(600e3, 0.15) == pytest.approx(403.7, rel=2e-3)


def test_closed_forms(fam):
    d = fam.to_dict()
    r0, l0, alpha0 = d["r0_m"], d["l0_m"], math.radians(d["alpha0_deg"])
    # E7 at eps = 0: V = pi r0^2 l0 (1 / sin^2(alpha0) - 1 / tan^2(alpha0)).
    v0 = math.pi * r0 ** 2 * l0 * (1 / math.sin(alpha0) ** 2 - 1 / math.tan(alpha0) ** 2)
    assert fam.volume(0.0) == pytest.approx(v0, rel=1e-14)
    # Buckling rule E26: no force at or beyond the free strain, none at P = 0.
    eps_free = fam.free_strain(400e3)
    assert fam.force(400e3, eps_free) == 0.0
    assert fam.force(400e3, eps_free + 0.01) == 0.0
    assert fam.force(0.0, 0.1) == 0.0
    assert fam.force(400e3, eps_free - 1e-3) > 0.0
    # The free strain fit is the cubic of the actuator file.
    c = d["free_strain"]["coefficients"]
    P = np.array([1e5, 3e5, 6e5])
    np.testing.assert_allclose(fam.free_strain(P), sum(ci * P ** i for i, ci in enumerate(c)), rtol=1e-14)
    # P_th(eps) is where eps_fit crosses eps.
    assert fam.free_strain(fam.threshold_pressure(0.1)) == pytest.approx(0.1, abs=1e-9)


def test_broadcasting_and_dtypes(fam):
    P = np.linspace(0, 700e3, 7)
    eps = np.linspace(-0.1, 0.3, 5)
    F = fam.force(P[:, None], eps[None, :])
    assert F.shape == (7, 5) and F.dtype == np.float64
    for i in range(7):
        for j in range(5):
            assert F[i, j] == fam.force(float(P[i]), float(eps[j]))
    assert isinstance(fam.force(600e3, 0.15), np.float64)
    assert fam.force([600e3], 0.15).shape == (1,)
    assert fam.force(np.array([], dtype=float), 0.1).shape == (0,)
    ints = fam.force(np.array([600000, 300000]), 0.1)  # integer arrays convert
    assert ints.dtype == np.float64 and ints[0] == fam.force(600e3, 0.1)
    # Non-contiguous and transposed inputs.
    grid = np.tile(P, (3, 1)).T[::2]
    np.testing.assert_array_equal(fam.force(grid, 0.1), np.vectorize(lambda p: fam.force(p, 0.1))(grid))


def test_large_array_uses_threads_and_matches_scalars(fam):
    rng = np.random.default_rng(1)
    P = rng.uniform(0, 700e3, 200_000)
    eps = rng.uniform(-0.2, 0.4, 200_000)
    F = fam.force(P, eps)
    idx = rng.integers(0, P.size, 50)
    for i in idx:
        assert F[i] == fam.force(P[i], eps[i])


def test_from_dict_round_trip(fam):
    d = fam.to_dict()
    again = famvr.Actuator.from_dict(d)
    assert again.force(500e3, 0.12) == fam.force(500e3, 0.12)
    d["blocked_force"]["coefficients"] = [0, 2 * 6.877e-4, -2 * 1.156e-10]
    assert famvr.Actuator.from_dict(d).force(500e3, 0.0) == pytest.approx(2 * fam.force(500e3, 0.0), rel=1e-12)


def test_type_and_value_errors_name_the_argument(fam):
    with pytest.raises(TypeError, match="force: P"):
        fam.force("600", 0.1)
    with pytest.raises(TypeError, match="force: eps"):
        fam.force(600e3, None)
    with pytest.raises(ValueError, match=r"force: P must be finite, >= 0 Pa; P\[1\] = -5"):
        fam.force([1.0, -5.0], 0.1)
    with pytest.raises(ValueError, match="force: eps"):
        fam.force(1e5, np.nan)
    with pytest.raises(ValueError, match=r"shapes of P \(3,\), eps \(4,\) do not broadcast"):
        fam.force(np.ones(3), np.zeros(4))
    with pytest.raises(ValueError, match="invert: p_sys"):
        fam.invert(100.0, 0.1, 900e3)
    with pytest.raises(TypeError, match="invert: units"):
        fam.invert(100.0, 0.1, 600e3, units=1.5)
    with pytest.raises(TypeError, match="from_dict: d"):
        famvr.Actuator.from_dict([1, 2])


def test_input_errors_carry_the_cli_message():
    missing = "/nonexistent/famvr_actuator.json"
    with pytest.raises(famvr.InputError) as e:
        famvr.Actuator.load(missing)
    assert isinstance(e.value, ValueError)
    assert str(e.value) == cli_error("actuator", "--actuator", missing, "--pressure-kPa", 100, "--strain", 0.1)
    d = famvr.Actuator.load(LATEX).to_dict()
    d["r0_m"] = -1.0
    with pytest.raises(famvr.InputError, match="r0_m"):
        famvr.Actuator.from_dict(d)


def test_invert_units_out_of_range_names_the_value():
    """units: an int within N's documented range 1..16; 2**63 is out of range (said with its value),
    not "must be an int, got int"; a complex number is refused by type."""
    a = famvr.Actuator.load()
    assert a.invert(10.0, 0.1, 5e5, units=16) > 0
    for bad in (17, 2**63, 0):
        with pytest.raises(ValueError, match=f"invert: units must be .*got {bad}$"):
            a.invert(10.0, 0.1, 5e5, units=bad)
    with pytest.raises(TypeError, match="units must be an int, got complex"):
        a.invert(10.0, 0.1, 5e5, units=1j)
    with pytest.raises(TypeError, match="control_map: points must be .*complex"):
        famvr.control_map(points=2j)
    with pytest.raises(famvr.InputError, match="control_map: points must be at most 2147483647, got 9223372036854775808"):
        famvr.control_map(points=2**63)


def test_fixed_end_net_force_and_bulge_vectorised():
    """docs/model.md section 17: the net force X25 (negative when compressed) and the bulge X29,
    over arrays, equal to the famvr program's, with the hand-computed 13.5 N of the EXAMPLE."""
    fixed = famvr.Actuator.load(source("data", "latex_fam_fixed_end.json"))
    assert fixed.resistive
    eps = np.array([-0.05, 0.0, 0.02, 0.15, 0.3])
    force = fixed.force(0.0, eps)
    np.testing.assert_allclose(force, [0.0, 0.0, -200.0 * 0.02, -13.5, -(8.0 + 50.0 * 0.26)], rtol=1e-12)
    bulge = fixed.bulge_mm(0.0, eps)
    np.testing.assert_allclose(bulge, 1e3 * 2 * 0.16 / math.pi * np.sqrt(np.maximum(eps, 0.0)), rtol=1e-12)
    cli = cli_json("actuator", "--actuator", source("data", "latex_fam_fixed_end.json"), "--pressure-kPa", 300,
                   "--strain", 0.2)
    assert fixed.force(300e3, 0.2) == cli["force_N"]
    assert fixed.bulge_mm(300e3, 0.2) == cli["bulge_mm"]
    # Below the free strain the net force is the study's E15.
    assert fixed.force(600e3, 0.1) == famvr.Actuator.load(LATEX).force(600e3, 0.1)
