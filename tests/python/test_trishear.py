"""tridem.trishear against the analytic rigid blocks, its own inverse and `tridem trishear`."""
import csv
import math

import numpy as np
import pytest

import tridem
from conftest import tridem_cli

FOLD = dict(dip=30, ps=1.5, apex=60, slip=10)


def test_forward_then_backward_restores_the_points():
    m = tridem.trishear.forward(beds=[2, 4, 6], x_range=(-20, 30), dx=0.5, **FOLD)
    assert m.initial.shape == m.final.shape == (3 * 101, 2)
    assert np.max(np.abs(m.final - m.initial)) > 5  # the points moved
    r = tridem.trishear.backward(m.final, bed=m.bed, **FOLD)
    # docs/trishear.md: the integration error is below 1e-7 for |slip| <= 30 at 100 increments.
    assert np.max(np.abs(r.final - m.initial)) < 1e-6
    assert list(r.bed) == list(m.bed)


def test_rigid_blocks_move_as_the_analytic_solution():
    # Far up-left of the tip: hanging wall, translated by slip (cos dip, sin dip); far down-right:
    # footwall, fixed (docs/ARCHITECTURE.md conventions).
    pts = np.array([[-40.0, 5.0], [40.0, -30.0]])
    m = tridem.trishear.forward(pts, **FOLD)
    d = math.radians(30)
    assert m.final[0] == pytest.approx([-40 + 10 * math.cos(d), 5 + 10 * math.sin(d)], abs=1e-12)
    assert m.final[1] == pytest.approx([40, -30], abs=1e-12)
    assert m.final_tip == pytest.approx((15 * math.cos(d), 15 * math.sin(d)), abs=1e-12)


def test_forward_equals_the_cli(tmp_path):
    out = tmp_path / "fold.csv"
    tridem_cli("trishear", "--dip", 30, "--ps", 1.5, "--apex", 60, "--slip", 10, "--s", 2,
               "--tip", "1,-0.5", "--beds", "2,4", "--x-range", "-10,10", "--dx", 0.25,
               "-o", out)
    rows = list(csv.DictReader(open(out)))
    m = tridem.trishear.forward(beds=[2, 4], x_range=(-10, 10), dx=0.25, s=2, tip=(1, -0.5),
                                **FOLD)
    assert len(rows) == len(m)
    cli = np.array([[float(r["x"]), float(r["y"])] for r in rows])
    assert np.array_equal(cli, m.final)  # shortest round-trip text: the same doubles
    assert [int(r["bed"]) for r in rows] == list(m.bed)


def test_sense_and_growth_equal_the_cli(tmp_path):
    normal = tridem.trishear.forward(beds=[3], dip=60, ps=1, apex=50, slip=4, sense="normal")
    signed = tridem.trishear.forward(beds=[3], dip=60, ps=1, apex=50, slip=-4)
    assert normal.slip == -4
    assert np.array_equal(normal.final, signed.final)

    out = tmp_path / "growth.csv"
    tridem_cli("trishear", "--dip", 45, "--ps", 2, "--apex", 60, "--slip", 6, "--beds", "4,8",
               "--growth-rate", 0.5, "--growth-every", 3, "--x-range", "-20,20", "-o", out)
    rows = [r for r in csv.DictReader(open(out)) if r["growth"] == "1"]
    g = tridem.trishear.forward(beds=[4, 8], dip=45, ps=2, apex=60, slip=6, growth_rate=0.5,
                                growth_every=3, x_range=(-20, 20))
    assert len(rows) == len(g.growth_bed) > 0
    assert np.array_equal(np.array([[float(r["x"]), float(r["y"])] for r in rows]),
                          g.growth_deformed)
    assert np.array_equal(np.array([float(r["deposition_slip"]) for r in rows]),
                          g.deposition_slip)
    same = tridem.trishear.forward(beds=[4, 8], dip=45, ps=2, apex=60, slip=6,
                                   growth_beds=[(3, 8.0 + 1.5), (6, 8.0 + 3.0)], x_range=(-20, 20))
    assert np.array_equal(same.growth_deformed, g.growth_deformed)


@pytest.mark.parametrize("keywords, message", [
    (dict(dip=100), "--dip = 100: must lie in (0, 90] degrees"),
    (dict(apex=200), "--apex = 200: must lie in (0, 180) degrees"),
    (dict(ps=-1), "--ps = -1: the propagation-to-slip ratio must be >= 0"),
    (dict(s=0), "--s = 0: the concentration factor must be > 0"),
    (dict(sense="sideways"), "--sense = sideways: must be one of reverse, normal"),
    (dict(increments=0), "--increments = 0: must be at least 1"),
    (dict(dx=0), "--dx = 0: must be > 0"),
])
def test_bad_input_gives_the_cli_message(keywords, message):
    args = dict(FOLD, beds=[2])
    args.update(keywords)
    with pytest.raises(ValueError) as e:
        tridem.trishear.forward(**args)
    assert str(e.value) == message


def test_bad_points_name_the_field():
    with pytest.raises(ValueError, match=r"^points = array of shape \(4, 3\): must have shape"):
        tridem.trishear.forward(np.zeros((4, 3)), **FOLD)
    with pytest.raises(ValueError, match=r"^points = nan: point 1, y: must be finite"):
        tridem.trishear.forward(np.array([[0.0, 1.0], [2.0, np.nan]]), **FOLD)
    with pytest.raises(ValueError, match=r"^--points/--beds = \(none\)"):
        tridem.trishear.forward(**FOLD)


def test_results_are_arrays_the_module_owns_without_a_copy():
    m = tridem.trishear.forward(beds=[2], **FOLD)
    assert m.final.dtype == np.float64 and m.final.flags.c_contiguous
    assert m.final.base is not None  # a view of the C++ result (its capsule), not a copy
