"""tridem.run: a run file read lazily (against h5py) and tridem.simulate (dict, TOML file,
progress callback, a callback that raises, bad config)."""
import os

import numpy as np
import pytest

import tridem
from conftest import TINY


def test_frames_are_read_lazily_and_equal_h5py(tiny_run):
    h5py = pytest.importorskip("h5py")
    with tridem.run.open(tiny_run) as run:
        assert run.frames.steps[-3:] == [1000, 2000, 4000]
        last = run.frames[-1]
        assert last.step == 4000 and last.slip == pytest.approx(4.0)
        assert "position" not in last._arrays  # nothing read yet
        xy = last.position
        assert xy.shape == (run.attributes["particles"], 2)
        with h5py.File(tiny_run, "r") as f:
            assert np.array_equal(xy, f["frames/4000/position"][:])
            assert np.array_equal(last.bond_intact, f["frames/4000/bond_intact"][:])
            assert np.array_equal(run.particles["radius"], f["particles/radius"][:])
            assert np.array_equal(run.window(1000, 2000), f["displacement/1000_2000"][:])
            assert run.attributes["fault_dip_deg"] == f.attrs["fault_dip_deg"]
        assert last.broken_bonds == int(np.sum(last.bond_intact == 0))
        assert run.frame("last") is last
        assert not run.particles["radius"].flags.writeable  # a view of the reader's memory


def test_bad_frames_and_files(tiny_run, tmp_path):
    with tridem.run.open(tiny_run) as run:
        with pytest.raises(ValueError, match="^--frame = 1234: "):
            run.frame(1234)
    with pytest.raises(ValueError, match="^run file = .*nothing.h5"):
        tridem.run.open(tmp_path / "nothing.h5")


def test_simulate_reports_progress_and_a_toml_file_gives_the_same_run(tmp_path, tiny_run):
    seen = []
    a = tridem.simulate(TINY, tmp_path / "a.h5", progress=lambda *p: seen.append(p),
                        progress_every=1000)
    assert [s[0] for s in seen] == [0, 1000, 2000, 3000, 4000]  # dem::run reports step 0 too
    assert all(s[1] == 4000 for s in seen)
    assert seen[-1][2] == pytest.approx(4.0)  # slip = steps x slip-per-step
    toml = tmp_path / "tiny.toml"
    toml.write_text(tridem.run.config_toml(TINY))
    b = tridem.simulate(toml, tmp_path / "b.h5")
    with tridem.run.open(tiny_run) as c:
        for run in (a, b):
            assert np.array_equal(run.frames[-1].position, c.frames[-1].position)
            run.close()


def test_a_callback_that_raises_stops_the_run_cleanly(tmp_path):
    class Stop(Exception):
        pass

    def stop(step, steps, slip, broken):
        if step >= 2000:
            raise Stop(step)

    out = tmp_path / "stopped.h5"
    with pytest.raises(Stop):
        tridem.simulate(TINY, out, progress=stop, progress_every=1000)
    assert os.listdir(tmp_path) == []  # no run file, no sidecar, no temporary


@pytest.mark.parametrize("change, message", [
    ({"breaking-strain": -1.0}, "--breaking-strain = -1"),
    ({"steps": 0}, "--steps = 0"),
    ({"nonsense-key": 1}, "nonsense-key"),
])
def test_bad_config_gives_the_cli_message(tmp_path, change, message):
    config = dict(TINY, **change)
    with pytest.raises(ValueError) as e:
        tridem.simulate(config, tmp_path / "bad.h5")
    assert message in str(e.value)
    assert os.listdir(tmp_path) == []
