"""tridem.fit on synthetic folds of known parameters, against `tridem fit --json`."""
import json
import math

import numpy as np
import pytest

import tridem
from conftest import tridem_cli

TRUTH = dict(dip=30, ps=1.5, apex=60, slip=10)
FAST = dict(evaluations=200, starts=2, map="11x11")


def noisy_pairs(sigma=0.05, seed=7):
    m = tridem.trishear.forward(beds=[2, 4, 6, 8], x_range=(-20, 30), dx=1.0, **TRUTH)
    rng = np.random.default_rng(seed)
    return m.initial, m.final + rng.normal(0, sigma, m.final.shape)


def test_traces_of_an_exact_forward_model_give_back_its_parameters():
    m = tridem.trishear.forward(beds=[2, 4, 6], x_range=(-20, 30), dx=0.5, **TRUTH)
    # The CLI's default global budget: with 200 evaluations and 2 starts this problem stops in a
    # local minimum (measured: p/s 0.84, rms 0.08), which the default 800 avoid.
    r = tridem.fit.traces(m.traces(), dip=30, fix={"slip": 10},
                          bed_elevations={0: 2, 1: 4, 2: 6}, map="11x11")
    assert r.converged
    assert r.mode == "traces"
    # Exact data: the fit's own tolerance, far inside any physical uncertainty.
    assert r.ps == pytest.approx(1.5, abs=1e-3)
    assert r.apex_deg == pytest.approx(60, abs=0.05)
    assert r.rms < 1e-4
    mm = r.misfit_map
    assert mm["rms"].shape == (11, 11)
    i, j = np.unravel_index(np.nanargmin(mm["rms"]), mm["rms"].shape)
    # The map's lowest node is a neighbour of the truth on its grid.
    assert abs(mm["ps"][i] - 1.5) <= np.diff(mm["ps"]).max()
    assert abs(mm["apex_deg"][j] - 60) <= np.diff(mm["apex_deg"]).max()


def test_noisy_pairs_recover_ps_and_apex_within_the_bootstrap_interval():
    initial, observed = noisy_pairs()
    r = tridem.fit.pairs(initial, observed, dip=30, free="ps,apex,tip,slip", bootstrap=200,
                         **FAST)
    assert r.converged and r.covariance_ok
    ci = r.intervals
    assert ci["ps"]["ci95"][0] <= 1.5 <= ci["ps"]["ci95"][1]
    assert ci["apex_deg"]["ci95"][0] <= 60 <= ci["apex_deg"]["ci95"][1]
    # And within 3 sigma of the covariance's one-sigma.
    assert abs(r.ps - 1.5) < 3 * r.sigmas["ps"]
    assert abs(r.apex_deg - 60) < 3 * r.sigmas["apex_deg"]
    # rms = sqrt(sum of squared residual components / n_obs) over n_obs points (fit/fit.hpp): for
    # noise of sigma per coordinate, sqrt(2) sigma (less 4 fitted parameters of ~2n components).
    assert r.rms == pytest.approx(0.05 * math.sqrt(2), rel=0.15)
    assert len(r.bootstrap["ps_samples"]) == 200


def test_to_dict_is_the_json_the_cli_writes(tmp_path):
    initial, observed = noisy_pairs()
    csv = tmp_path / "pairs.csv"
    with open(csv, "w") as f:
        f.write("x0,y0,x,y\n")
        for (a, b), (c, d) in zip(initial, observed):
            f.write(f"{a!r},{b!r},{c!r},{d!r}\n")
    options = dict(dip=30, free=["ps", "apex", "tip", "slip"], profile_ps=5, **FAST)
    py = tridem.fit.pairs(csv, **options).to_dict()
    cli = json.loads(tridem_cli("fit", "--pairs", csv, "--dip", 30, "--free",
                                "ps,apex,tip,slip", "--profile-ps", 5, "--evaluations", 200,
                                "--starts", 2, "--map", "11x11", "--json").stdout)
    timings = {"seconds", "global_seconds", "polish_seconds", "map_seconds", "profile_seconds"}
    assert set(py) == set(cli)
    for key in set(cli) - timings:
        if key == "ps_profile":
            py[key].pop("seconds", None), cli[key].pop("seconds", None)
        assert py[key] == cli[key], key
    for key in ("minima", "termination", "converged", "sigma", "misfit_map", "ps_profile"):
        assert key in py


def test_run_file_fit_equals_the_cli(tiny_run):
    r = tridem.fit.run_file(tiny_run, frame="last", store=False, **FAST)
    cli = json.loads(tridem_cli("fit", tiny_run, "--frame", "last", "--no-store", "--json",
                                "--evaluations", 200, "--starts", 2, "--map", "11x11").stdout)
    assert r.frame == 4000 and r.frames == [4000]
    for p in tridem.fit.PARAMETERS:
        assert r[p] == cli[p], p
    assert r.n_obs == cli["n_obs"]
    with tridem.run.open(tiny_run) as run:
        assert run.fit(4000) is None  # store=False wrote nothing


def test_a_stored_fit_reads_back(tmp_path, tiny_run):
    out = tmp_path / "fit.h5"
    r = tridem.fit.run_file(tiny_run, frame=2000, store=False, output=out, **FAST)
    back = tridem.fit.read(out, group="fit")
    assert back.values == r.values and back.frame == 2000


@pytest.mark.parametrize("keywords, message", [
    (dict(evaluations=-1), "--evaluations = -1: must lie in [0, 1000000] (default 800)"),
    (dict(dip=95), "--dip = 95: must lie in (0, 90] degrees"),
    (dict(map="3by3"), "--map = 3by3: expected NPSxNAPEX (e.g. 21x21) or 0"),
    (dict(bootstrap_method="magic"), "--bootstrap-method = magic: must be linearized or polish"),
])
def test_bad_input_gives_the_cli_message(keywords, message):
    initial, observed = noisy_pairs()
    with pytest.raises(ValueError) as e:
        tridem.fit.pairs(initial, observed, **keywords)
    assert str(e.value) == message


def test_bad_names_and_files():
    initial, observed = noisy_pairs()
    with pytest.raises(ValueError, match="--fix"):
        tridem.fit.pairs(initial, observed, fix={"nonsense": 1})
    with pytest.raises(ValueError, match="^--pairs = .*missing.csv"):
        tridem.fit.pairs("missing.csv")
    with pytest.raises(TypeError, match="unexpected keyword argument 'frobnicate'"):
        tridem.fit.pairs(initial, observed, frobnicate=1)
