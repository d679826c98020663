"""Tests of the global sensitivity layer (seatmoo.sensitivity)."""

import math

import matplotlib
import numpy as np
import pandas as pd
import pytest

from seatmoo.excitation import band_limited_noise
from seatmoo.parameters import SeatParameters
from seatmoo.presets import PAPER_RMS
from seatmoo.sensitivity import (
    HEADLINE_DESIGN,
    OIL,
    RANGES,
    constants_from,
    given_data,
    oil_viscosity,
    sobol,
)
from seatmoo.simulation import simulate

matplotlib.use("Agg")

A, B = 7.0, 0.1


def _ishigami(X):
    return np.sin(X[:, 0]) + A * np.sin(X[:, 1]) ** 2 + B * X[:, 2] ** 4 * np.sin(X[:, 0])


def _ishigami_indices():
    # Closed form (Ishigami and Homma 1990; Sobol' and Levitan 1999) for inputs uniform
    # on [-pi, pi]: S1 = 0.314, 0.442, 0 and ST = 0.558, 0.442, 0.244 for a = 7, b = 0.1.
    pi = math.pi
    V = A**2 / 8 + B * pi**4 / 5 + B**2 * pi**8 / 18 + 0.5
    V1 = 0.5 * (1 + B * pi**4 / 5) ** 2
    V2 = A**2 / 8
    V13 = B**2 * pi**8 * (1 / 18 - 1 / 50)
    return np.array([V1, V2, 0.0]) / V, np.array([V1 + V13, V2, V13]) / V, V13 / V


def test_ishigami_indices_fall_in_their_bootstrap_intervals():
    S1, ST, S13 = _ishigami_indices()
    np.testing.assert_allclose(S1, [0.3139, 0.4424, 0.0], atol=1e-4)  # the published values
    np.testing.assert_allclose(ST, [0.5576, 0.4424, 0.2437], atol=1e-4)
    inputs = {name: (-math.pi, math.pi) for name in ("x1", "x2", "x3")}
    result = sobol(_ishigami, N=2048, inputs=inputs, outputs=("y",), progress=False)
    table = result.to_pandas()
    assert list(table.columns[:6]) == ["objective", "input", "S1", "S1_conf", "ST", "ST_conf"]
    assert list(table["input"]) == ["x1", "x2", "x3"]
    # each estimate within its own 95 % bootstrap half-width of the closed form
    assert (np.abs(table["S1"] - S1) <= table["S1_conf"]).all(), table
    assert (np.abs(table["ST"] - ST) <= table["ST_conf"]).all(), table
    # the intervals are informative, not vacuous (N = 2048: half-widths of 0.02-0.06,
    # a tenth of the larger indices)
    assert (table[["S1_conf", "ST_conf"]] < 0.08).all().all()
    s2 = result.second_order.set_index(["input_1", "input_2"])
    assert abs(s2.loc[("x1", "x3"), "S2"] - S13) <= s2.loc[("x1", "x3"), "S2_conf"]
    assert result.config["n_evaluations"] == 2048 * (2 * 3 + 2)
    assert result.ranking("y").index[0] == "x1"
    # the tables and the JSON config rebuild the same result
    import json

    from seatmoo.sensitivity import SensitivityResult

    again = SensitivityResult.from_tables(
        result.to_tables(), json.loads(json.dumps(result.config))
    )
    assert again.to_pandas().equals(table) and again.samples.equals(result.samples)


def test_without_second_order_the_cost_is_N_times_D_plus_2():
    inputs = {name: (-math.pi, math.pi) for name in ("x1", "x2", "x3")}
    result = sobol(
        _ishigami, N=256, inputs=inputs, outputs=("y",), second_order=False, progress=False
    )
    assert result.config["n_evaluations"] == 256 * 5 and result.second_order is None


def test_N_not_a_power_of_two_is_rounded_up_with_a_warning():
    inputs = {"x1": (0.0, 1.0), "x2": (0.0, 1.0)}
    with pytest.warns(UserWarning, match="rounded up to N = 128"):
        result = sobol(
            lambda X: X.sum(axis=1), N=100, inputs=inputs, outputs=("y",), progress=False
        )
    assert result.config["N"] == 128
    with pytest.raises(ValueError, match="N must be an integer >= 2"):
        sobol(lambda X: X[:, 0], N=1, inputs=inputs, outputs=("y",), progress=False)


def test_bad_inputs_are_refused_with_their_names():
    with pytest.raises(ValueError, match=r"unknown input\(s\) \['mass'\]"):
        sobol("constants", N=8, inputs=["mass", "c_b1"], progress=False)
    with pytest.raises(ValueError, match="lower < upper"):
        sobol("constants", N=8, inputs={"m": (20.0, 10.0), "c_b1": (1e4, 2e4)}, progress=False)
    with pytest.raises(ValueError, match="unknown input 'mass'"):
        sobol("constants", N=8, inputs={"mass": (10.0, 20.0), "c_b1": (1e4, 2e4)}, progress=False)
    with pytest.raises(ValueError, match="unknown design variable"):
        sobol("design", N=8, inputs=["d_s", "k"], progress=False)
    with pytest.raises(ValueError, match="model must be"):
        sobol("grid", N=8, progress=False)
    with pytest.raises(ValueError, match="needs inputs="):
        sobol(_ishigami, N=8, progress=False)


def test_oil_viscosity_passes_through_the_two_published_points():
    # ISO VG 10: the relation is fitted to 10 cSt at 40 degC and 2.7 cSt at 100 degC
    assert oil_viscosity(313.15) == pytest.approx(OIL["nu_40"], rel=1e-12)
    assert oil_viscosity(373.15) == pytest.approx(OIL["nu_100"], rel=1e-12)
    # and meets the default 20 cSt of SeatParameters near 20 degC (within 2 %)
    assert oil_viscosity(293.15) == pytest.approx(SeatParameters().nu_o, rel=0.02)
    nu = oil_viscosity(np.array([253.15, 333.15]))
    assert nu[0] > 150e-6 and 4e-6 < nu[1] < 8e-6  # -20 degC thick, +60 degC thin
    with pytest.raises(ValueError, match=r"temperature must be finite and > 0 \[K\]"):
        oil_viscosity(-1.0)


def test_constants_model_runs_are_the_simulator_with_those_constants():
    record = band_limited_noise(20.0, 200.0, rms=PAPER_RMS, seed=2)
    result = sobol(
        "constants",
        N=8,
        inputs=["m", "T_oil", "c_b1"],
        excitation=record,
        second_order=False,
        progress=False,
    )
    row = result.samples.iloc[3]
    params = constants_from({k: row[k] for k in ("m", "T_oil", "c_b1")})
    assert params.nu_o == oil_viscosity(row["T_oil"])
    direct = simulate(HEADLINE_DESIGN, record, params)
    assert direct["seat"].iloc[0] == row["seat"] and direct["rs"].iloc[0] == row["rs"]
    assert result.config["model"] == "constants" and result.config["design"] == list(
        HEADLINE_DESIGN
    )


def test_every_range_is_ordered_and_has_a_source():
    for name, r in RANGES.items():
        assert r.lower < r.upper and r.source and r.unit, name
    with pytest.raises(ValueError, match="unknown constant"):
        constants_from({"mass": 10.0})


@pytest.mark.slow
def test_given_data_indices_from_a_table_and_the_plot():
    from seatmoo.grid import full_factorial

    record = band_limited_noise(20.0, 200.0, rms=PAPER_RMS, seed=3)
    grid = full_factorial(4, record, progress=False)
    for method in ("rbd_fast", "delta"):
        result = given_data(grid, method, num_resamples=20)  # delta's bootstrap is slow
        table = result.to_pandas()
        assert len(table) == 8 and table["ST"].isna().all()
        assert table["S1"].notna().all()
        assert result.config["source"]["kind"] == "grid"
    # the friction force drives SEAT on this grid (friction-dominated at 12-50 N)
    assert result.ranking("seat", by="delta").index[0] == "F_c"
    fig = result.plot()
    assert len(fig.axes) == 2
    with pytest.raises(ValueError, match="method must be"):
        given_data(grid, "pawn")
    with pytest.raises(ValueError, match="lacks the columns"):
        given_data(grid.table.drop(columns="rs"))


def test_sobol_runs_are_stored_and_reused(tmp_path):
    from seatmoo.store import ResultStore

    store = ResultStore(tmp_path / "store")
    record = band_limited_noise(10.0, 200.0, rms=PAPER_RMS, seed=4)
    kwargs = dict(N=8, excitation=record, second_order=False, progress=False, store=store)
    first = sobol("design", **kwargs)
    runs = store.runs()
    assert list(runs["kind"]) == ["sensitivity"] and runs["n_designs"].iloc[0] == 8 * 6
    again = sobol("design", **kwargs)  # loaded, not recomputed
    assert len(store.runs()) == 1
    assert again.to_pandas().equals(first.to_pandas())
    assert again.samples.equals(first.samples)
    loaded = store.load(store.runs()["id"].iloc[0])
    assert isinstance(loaded, type(first)) and loaded.config == first.config
    assert len(loaded.front()) >= 1
    fig = loaded.plot()
    assert len(fig.axes) == 2


def test_sobol_runs_on_a_measured_record_are_found_again(tmp_path):
    # a measured record (no spec to regenerate it) is identified by its samples: the run
    # must be looked up under the id it was saved under
    from seatmoo.excitation import Excitation
    from seatmoo.store import ResultStore

    store = ResultStore(tmp_path / "store")
    noise = band_limited_noise(6.0, 200.0, rms=PAPER_RMS, seed=5)
    record = Excitation.from_array(noise.acceleration, fs=200.0)
    kwargs = dict(N=4, excitation=record, second_order=False, progress=False, store=store)
    sobol("design", **kwargs)
    sobol("design", **kwargs)
    assert len(store.runs()) == 1


def test_stored_sobol_runs_carry_their_id_and_announce_their_reuse(tmp_path, capsys):
    # the store's run template: the id on the result, the reuse said on stderr, and a
    # run left partial (here: its manifest deleted) computed again under the same id
    from seatmoo.store import ResultStore

    store = ResultStore(tmp_path / "store")
    record = band_limited_noise(6.0, 200.0, rms=PAPER_RMS, seed=6)
    kwargs = dict(N=4, excitation=record, second_order=False, progress=False, store=store)
    first = sobol("design", **kwargs)
    assert store.runs()["id"].tolist() == [first.run_id]
    capsys.readouterr()
    again = sobol("design", **kwargs)
    assert again.run_id == first.run_id
    assert f"seatmoo: reusing {first.run_id} computed" in capsys.readouterr().err
    (store.path / first.run_id / "manifest.json").unlink()
    redone = sobol("design", **kwargs)
    err = capsys.readouterr().err
    assert f"{first.run_id} was interrupted: computing it again from the start" in err
    assert redone.run_id == first.run_id
    assert store.runs()[["id", "status"]].values.tolist() == [[first.run_id, "complete"]]
    pd.testing.assert_frame_equal(redone.to_pandas(), first.to_pandas(), check_exact=True)


def test_a_refused_stored_sobol_run_leaves_no_partial_run(tmp_path, monkeypatch, capsys):
    # a model that gives no finite objective is refused after its evaluations, before
    # the run kept any work: no folder is left for the next call to "resume"
    import seatmoo.sensitivity.analysis as analysis
    from seatmoo.store import ResultStore

    store = ResultStore(tmp_path / "store")
    record = band_limited_noise(10.0, 200.0, rms=PAPER_RMS, seed=4)
    kwargs = dict(N=4, excitation=record, second_order=False, progress=False, store=store)
    real = analysis._evaluate
    monkeypatch.setattr(analysis, "_evaluate", lambda *a: np.full_like(real(*a), np.nan))
    with pytest.raises(ValueError, match="narrow the ranges"):
        sobol("design", **kwargs)
    assert len(store.runs()) == 0
    assert [p.name for p in store.path.iterdir() if not p.name.startswith(".")] == []
    monkeypatch.setattr(analysis, "_evaluate", real)
    capsys.readouterr()
    result = sobol("design", **kwargs)  # computed anew, not "resumed"
    assert "interrupted" not in capsys.readouterr().err
    assert store.runs()[["id", "status"]].values.tolist() == [[result.run_id, "complete"]]


def test_a_run_that_kept_work_stays_partial_after_an_error(tmp_path):
    # the store's protocol: an error after the compute kept work (a checkpoint) leaves
    # the run partial, for the next call to resume
    from seatmoo.store import ResultStore
    from seatmoo.store.protocol import run_or_reuse

    store = ResultStore(tmp_path / "store")
    record = band_limited_noise(4.0, 200.0, rms=PAPER_RMS, seed=4)
    config = {
        "kind": "sensitivity",
        "method": "sobol",
        "model": "design",
        "inputs": {"d_s": [1e-3, 2e-3]},
        "outputs": ["seat"],
        "N": 4,
        "n_evaluations": 12,
        "second_order": False,
        "num_resamples": 100,
        "conf_level": 0.95,
        "seed": 0,
        "excitation": record.to_spec(),
        "params": SeatParameters().to_dict(),
    }

    def compute(run):
        run.save_checkpoint(b"state")
        raise RuntimeError("stopped")

    with pytest.raises(RuntimeError, match="stopped"):
        run_or_reuse(store, config, compute, progress=False)
    assert store.runs()["status"].tolist() == ["partial"]
