"""Independent draws, their verification, screening and the one-call robust design.

References outside the code: the WHO LMS table read directly (scipy.stats.norm), a
forward Monte-Carlo draw of (month, sex, LMS weight) children, numpy quantiles,
scipy.stats.t and scipy.stats.binomtest intervals, scipy.stats.binom order-statistic
ranks.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from seatmoo.children import GROUPS, who_weight_for_age
from seatmoo.design import VARIABLES, DesignSpace
from seatmoo.robust.design import (
    RobustDesignResult,
    robust_design,
    screen,
    training_sets,
)
from seatmoo.robust.scenarios import SAMPLE_SEEDS, ScenarioSet, check_disjoint
from seatmoo.robust.statistics import TooFewDrawsWarning, mean_interval
from seatmoo.robust.verification import SUMMARY_COLUMNS, verify, verify_run
from seatmoo.store import ResultStore

# three designs of the paper's space with strokes of a few to a few tens of mm
DESIGNS = np.array(
    [
        [0.0015, -0.005, 0.002, 25.0],
        [0.0025, 0.0, 0.001, 18.0],
        [0.0010, -0.010, 0.004, 40.0],
    ]
)


def _short(n, seed, **kw):
    """Draws on a 10 s record (the paper's spec shortened): cheap simulations."""
    from seatmoo.excitation import Excitation
    from seatmoo.presets import paper_excitation

    spec = {k: v for k, v in paper_excitation().to_spec().items() if k != "name"}
    return ScenarioSet.sample(
        "R44-I", n, seed=seed, excitation=Excitation.from_spec({**spec, "duration": 10.0}), **kw
    )


# ------------------------------------------------------------------- the WHO draws
def _who_cdf(group):
    """CDF of the group's mass, read directly from the WHO LMS table (restricted)."""
    g = GROUPS[group]
    t = who_weight_for_age()
    rows = t[(t.month >= g.months[0]) & (t.month <= g.months[1])]
    L, M, S = (rows[c].to_numpy()[:, None] for c in ("L", "M", "S"))

    def raw(w):
        w = np.atleast_1d(np.asarray(w, dtype=float))[None, :]
        return stats.norm.cdf(((w / M) ** L - 1) / (L * S)).mean(axis=0)

    lo, hi = raw(g.mass_limits[0])[0], raw(g.mass_limits[1])[0]
    return lambda w: (np.clip(raw(w), lo, hi) - lo) / (hi - lo)


def _forward_draws(group, n, seed):
    """Children drawn forward: a month, a sex, a weight of that month's LMS law, kept
    inside the group's mass limits (rejection)."""
    g = GROUPS[group]
    t = who_weight_for_age().set_index(["month", "sex"])
    rng = np.random.default_rng(seed)
    m = 4 * n  # more than enough: R44-I's limits reject about a tenth of the children
    months = rng.integers(g.months[0], g.months[1] + 1, size=m)
    sexes = rng.choice(["male", "female"], size=m)
    lms = t.loc[list(zip(months, sexes, strict=True)), ["L", "M", "S"]].to_numpy()
    L, M, S = lms.T
    w = M * (1 + L * S * rng.standard_normal(m)) ** (1 / L)
    w = w[(w >= g.mass_limits[0]) & (w <= g.mass_limits[1])]
    assert len(w) >= n
    return w[:n]


def test_sampled_masses_follow_the_who_distribution():
    draws = _short(400, seed=11)
    masses = np.array([s.values["child_mass"] for s in draws])
    # one-sample KS against the CDF read from the table. For a correct sampler p is
    # uniform: this fixed seed fails with probability 0.001 (a fixed outcome once passed)
    assert stats.kstest(masses, _who_cdf("R44-I")).pvalue > 1e-3
    # two-sample KS against children drawn forward (month, sex, LMS weight, rejection):
    # another construction of the same distribution
    assert stats.ks_2samp(masses, _forward_draws("R44-I", 2000, seed=5)).pvalue > 1e-3
    # the test has power: the same masses are not group II's, nor the unrestricted law
    assert stats.kstest(masses, _who_cdf("R44-II")).pvalue < 1e-6
    assert masses.min() >= 9.0 and masses.max() <= 18.0  # the group's limits (ECE R44)
    # the suspended mass is the shell plus the child
    np.testing.assert_allclose(draws.masses, masses + draws.shell_mass, rtol=0, atol=0)


def test_sampled_seeds_are_distinct_large_and_reproducible():
    a = _short(60, seed=3)
    seeds = [s.values["seed"] for s in a]
    assert len(set(seeds)) == 60
    assert min(seeds) >= SAMPLE_SEEDS[0] > 5 and max(seeds) < SAMPLE_SEEDS[1]
    assert np.allclose(a.weights, 1 / 60, rtol=1e-15)
    b = _short(60, seed=3)
    assert a.to_config() == b.to_config()
    assert _short(60, seed=4).to_config() != a.to_config()
    # exclude: the same stream again must draw every seed anew
    c = _short(60, seed=3, exclude=a)
    assert not set(seeds) & {s.values["seed"] for s in c}
    check_disjoint(a, c)


def test_sample_refuses_bad_arguments():
    with pytest.raises(ValueError, match="n .*integer >= 1"):
        ScenarioSet.sample("R44-I", 0, seed=1)
    with pytest.raises(ValueError, match="seed must be an integer >= 0"):
        ScenarioSet.sample("R44-I", 5, seed=-1)
    with pytest.raises(ValueError, match="group must be one of"):
        ScenarioSet.sample("R44-IV", 5, seed=1)


def test_paired_sets_round_trip_and_product_configs_are_unchanged():
    s = ScenarioSet.sample("R44-0+", 25, seed=8)
    config = s.to_config()
    assert config["paired"] is True
    again = ScenarioSet.from_config(config)
    assert again.to_config() == config
    assert [x.params.m for x in again] == [x.params.m for x in s]
    # a product set writes no "paired" key: a configuration stored before keeps its id
    from seatmoo.robust import RobustSeatProblem
    from seatmoo.robust.results import robust_grid_config
    from seatmoo.store.identity import run_id

    product = ScenarioSet.for_group("R44-I", 3, (1, 2, 3))
    assert "paired" not in product.to_config()
    # the set of for_group above as the commit before paired sets wrote it (one
    # processor's WHO quantiles, unrounded): its configuration keeps that commit's id
    written = product.to_config()
    written["axes"]["child_mass"] = [10.391662771622245, 12.675089838881156, 15.216666590953821]
    written["weights"] = (
        [0.1111111111111111] * 3 + [0.11111111111111115] * 3 + [0.11111111111111109] * 3
    )
    config = robust_grid_config(7, RobustSeatProblem(ScenarioSet.from_config(written)))
    assert run_id(config) == "robust_grid-2e3181e0ca60"
    # the masses are now rounded to a milligram (seatmoo.children.MASS_DECIMALS), the
    # same on any processor, and so is the id of the set computed here
    assert product.to_config()["axes"]["child_mass"] == [10.391663, 12.67509, 15.216667]
    config = robust_grid_config(7, RobustSeatProblem(product))
    assert run_id(config) == "robust_grid-746c0864b07b"
    with pytest.raises(ValueError, match="paired axes"):
        ScenarioSet({"child_mass": [9.0, 10.0], "seed": [1]}, paired=True)


def test_take_keeps_the_chosen_scenarios():
    s = ScenarioSet.for_group("R44-I", 3, (1, 2))
    sub = s.take([4, 0])
    assert sub.paired and len(sub) == 2
    assert [x.params.m for x in sub] == [s[4].params.m, s[0].params.m]
    assert sub[0].excitation.to_spec() == s[4].excitation.to_spec()
    np.testing.assert_allclose(sub.weights, [0.5, 0.5])
    with pytest.raises(ValueError, match="outside"):
        s.take([6])
    # the two scenarios taken share record seed 1 (a value repeated on one paired axis,
    # which a paired set allows); the same scenario twice is refused
    assert [x.values["seed"] for x in s.take([0, 2])] == [1, 1]
    with pytest.raises(ValueError, match="holds the scenario .* twice"):
        ScenarioSet({"child_mass": [9.0, 9.0], "seed": [1, 1]}, paired=True)


def test_overlap_is_refused_and_named():
    train = ScenarioSet.for_group("R44-I", 5, (1, 2, 3, 4, 5))
    with pytest.raises(ValueError, match=r"overlaps .* 25 of its 25 .*record seed 1"):
        check_disjoint(train, train)
    more = ScenarioSet.for_group("R44-I", 7, (1, 2, 3, 4, 5))  # the same records
    with pytest.raises(ValueError, match="repeat a training scenario"):
        check_disjoint(train, more)
    other_masses = ScenarioSet.product(child_mass=[10.5, 12.5], seed=[2, 9])
    with pytest.raises(ValueError, match="shares records .* 2 of its 4"):
        check_disjoint(train, other_masses)
    check_disjoint(train, other_masses, shared_records=True)  # accepted on request
    fresh, verify_set = training_sets("R44-I", n_train=30, n_verify=40, seed=1)
    check_disjoint(train, verify_set)
    check_disjoint(fresh, verify_set)


# ------------------------------------------------------------------- verification
def test_verify_matches_a_direct_computation():
    draws = _short(60, seed=21)
    per = draws.simulate(DESIGNS, n_jobs=1)
    seat = per["seat"].to_numpy().reshape(3, 60)
    rs = per["rs"].to_numpy().reshape(3, 60)
    limit = float(np.median(rs[0]))
    table = verify(DESIGNS, draws, limit=limit, n_jobs=1, progress=False)
    assert list(table.columns) == list(SUMMARY_COLUMNS)
    np.testing.assert_array_equal(table[list(VARIABLES)].to_numpy(), DESIGNS)
    # the same simulations in one process: the rows are the same bits, the statistics
    # are compared to 1e-12 relative (summation order of the means)
    tol = {"rtol": 1e-12, "atol": 0}
    np.testing.assert_allclose(table["seat"], seat.mean(axis=1), **tol)
    for i in range(3):
        lo, hi = stats.t.interval(0.95, 59, loc=seat[i].mean(), scale=stats.sem(seat[i]))
        np.testing.assert_allclose([table.seat_lo[i], table.seat_hi[i]], [lo, hi], **tol)
        q = np.quantile(rs[i], 0.95, method="inverted_cdf")
        assert table.rs_quantile[i] == q
        # the smallest rank k with P(Binomial(60, 0.95) <= k - 1) >= 0.95: the largest
        k = 1 + int(np.argmax(stats.binom.cdf(np.arange(60), 60, 0.95) >= 0.95))
        assert table.rs_quantile_ucb[i] == np.sort(rs[i])[k - 1]
        over = int((rs[i] > limit).sum())
        assert table.exceedance[i] == over / 60
        ci = stats.binomtest(over, 60).proportion_ci(0.95, method="exact")
        np.testing.assert_allclose(
            [table.exceedance_lo[i], table.exceedance_hi[i]], [ci.low, ci.high], rtol=1e-9
        )  # beta quantiles, 1e-9
        assert table.rs_worst[i] == rs[i].max()
    assert (table.n_verify == 60).all() and (table.status == "ok").all()


def test_verify_refuses_and_warns():
    draws = _short(20, seed=2)
    with pytest.raises(ValueError, match="looks like millimetres"):
        verify(DESIGNS, draws, limit=40.0)
    with pytest.raises(ValueError, match="quantile must lie in"):
        verify(DESIGNS, draws, quantile=95)
    with pytest.raises(ValueError, match="d_s must lie in"):
        verify(DESIGNS * 1e3, draws)
    with pytest.raises(ValueError, match=r"\(N, 4\)"):
        verify(DESIGNS[:, :3], draws)
    with pytest.warns(TooFewDrawsWarning, match="at least 59"):
        table = verify(DESIGNS[:1], draws, n_jobs=1, progress=False)
    assert np.isnan(table.rs_quantile_ucb[0])  # no order statistic is a bound


@pytest.mark.filterwarnings("ignore::seatmoo.robust.statistics.TooFewDrawsWarning")
def test_verify_run_resumes_after_an_interruption(tmp_path, monkeypatch):
    draws = _short(6, seed=4)
    X = DesignSpace.paper().grid(2)[:5]
    whole = verify_run(X, draws, n_jobs=1, progress=False)
    store = ResultStore(tmp_path, quiet=True)
    calls = []
    real = ScenarioSet.simulate

    def interrupted(self, designs, **kw):
        calls.append(len(designs))
        if len(calls) == 3:
            raise KeyboardInterrupt  # a kill during the third chunk
        return real(self, designs, **kw)

    monkeypatch.setattr(ScenarioSet, "simulate", interrupted)
    with pytest.raises(KeyboardInterrupt):
        verify_run(X, draws, n_jobs=1, progress=False, store=store, chunk_size=12)
    assert store.runs()["status"].tolist() == ["partial"]
    calls.clear()
    monkeypatch.setattr(
        ScenarioSet, "simulate", lambda self, d, **kw: calls.append(len(d)) or real(self, d, **kw)
    )
    resumed = verify_run(X, draws, n_jobs=1, progress=False, store=store, chunk_size=12)
    assert calls == [1]  # chunks of 2, 2 and 1 designs: the first two were kept
    pd.testing.assert_frame_equal(resumed.scenario_table, whole.scenario_table)
    pd.testing.assert_frame_equal(resumed.to_pandas(), whole.to_pandas())
    calls.clear()
    again = verify_run(X, draws, n_jobs=1, progress=False, store=store)
    assert calls == [] and store.runs()["status"].tolist() == ["complete"]
    pd.testing.assert_frame_equal(again.summary(0.9, 0.8, 0.01), whole.summary(0.9, 0.8, 0.01))
    assert store.runs()["kind"].tolist() == ["robust_verify"]


# ---------------------------------------------------------------------- screening
def test_screen_drops_only_designs_beaten_beyond_their_error():
    rng = np.random.default_rng(0)
    n = 12
    common = rng.normal(0.0, 0.05, n)  # the draws' effect, common to every design
    base_rs = 0.03 * np.exp(rng.normal(0.0, 0.1, n))
    seat = np.stack([0.60 + common, 0.62 + common, 0.60 + common + rng.normal(0, 0.05, n)])
    rs = np.stack([base_rs, base_rs * 1.2, base_rs * 1.2])
    kept = screen(seat, rs)
    # design 1 is beaten by design 0 by 0.02 in SEAT and 20 % in RS on every draw: dropped;
    # design 2 is as bad in RS but its SEAT difference is buried in its noise: kept
    assert kept.tolist() == [True, False, True]
    rs_fail = rs.copy()
    rs_fail[0, 3] = np.nan
    assert not screen(seat, rs_fail)[0]
    with pytest.raises(ValueError, match="at least 3 draws"):
        screen(seat[:, :2], rs[:, :2])


@pytest.mark.slow
def test_screened_front_equals_the_exhaustive_front():
    draws = _short(24, seed=31)
    X = DesignSpace.paper().grid(3)
    run = verify_run(X, draws, n_jobs=2, progress=False)
    exhaustive = run.summary(0.95, 0.95)
    per = run.scenario_table
    seat = per["seat"].to_numpy().reshape(len(X), 24)[:, :8]
    rs = per["rs"].to_numpy().reshape(len(X), 24)[:, :8]
    kept = screen(seat, rs)
    assert kept.sum() < len(X)  # the screening removes designs
    from seatmoo.results import non_dominated

    objectives = ("seat", "rs_quantile")
    full = non_dominated(exhaustive, objectives)
    screened = non_dominated(exhaustive[kept], objectives)
    pd.testing.assert_frame_equal(full, screened)


# ---------------------------------------------------------------------- selection
def _result(verified, max_stroke=0.040):
    train = verified.copy()
    train["seat"] = train["seat"] - 0.01
    train["rs_quantile"] = train["rs_quantile"] * 0.95
    empty = ScenarioSet.product(child_mass=[12.0])
    return RobustDesignResult(
        group="R44-I",
        max_stroke=max_stroke,
        quantile=0.95,
        confidence=0.95,
        train=train,
        verified=verified,
        sets=(empty, empty),
        screening={},
        run_ids={},
    )


def _verified_table():
    rows = []
    for i, (seat, q, ucb) in enumerate(
        [(0.57, 0.036, 0.0405), (0.58, 0.035, 0.0399), (0.59, 0.030, 0.033), (0.55, 0.05, 0.06)]
    ):
        rows.append(
            {
                "d_s": 0.001 + 1e-4 * i,
                "delta": -0.005,
                "d_o": 0.002,
                "F_c": 20.0,
                "seat": seat,
                "seat_lo": seat - 0.01,
                "seat_hi": seat + 0.01,
                "rs_quantile": q,
                "rs_quantile_ucb": ucb,
                "exceedance": 0.02,
                "exceedance_lo": 0.0,
                "exceedance_hi": 0.06,
                "n_verify": 150,
                "status": "ok",
            }
        )
    return pd.DataFrame(rows)


def test_selection_is_by_the_verified_upper_bound():
    result = _result(_verified_table())
    s = result.selected
    # design 0 has the lower SEAT and a quantile within 40 mm, but its bound is not
    assert s.seat == 0.58 and s.rs_quantile_ucb == 0.0399 and s.d_s == pytest.approx(0.0011)
    assert s.seat_ci == (pytest.approx(0.57), pytest.approx(0.59))
    assert list(s.index) == [
        *VARIABLES,
        "seat",
        "seat_ci",
        "rs_quantile",
        "rs_quantile_ucb",
        "exceedance",
        "exceedance_ci",
        "n_verify",
    ]
    table = result.to_pandas()
    assert table["selected"].sum() == 1 and table.loc[table.selected, "seat"].item() == 0.58
    assert table["meets_budget"].tolist() == [True, True, False, False]  # by training RS
    np.testing.assert_allclose(table["train_seat"] + 0.01, table["seat"])
    assert result.front()["seat"].tolist() == [0.59, 0.58, 0.57, 0.55]
    assert _result(_verified_table(), max_stroke=0.030).selected is None


def test_robust_design_refuses_mm_and_warns_on_few_draws():
    with pytest.raises(ValueError, match="looks like millimetres.*max_stroke=0.04"):
        robust_design("R44-I", max_stroke=40)
    with pytest.raises(ValueError, match="quantile must lie in"):
        robust_design("R44-I", max_stroke=0.04, quantile=95)
    # the warning comes before any simulation; n_screen=1 then stops the call
    with pytest.warns(TooFewDrawsWarning, match="n_verify=30"):
        with pytest.raises(ValueError, match="n_screen"):
            robust_design("R44-I", max_stroke=0.04, n_verify=30, n_screen=1)


# ---------------------------------------------------------------------------- CLI
def test_cli_robust_design_parses_mm_and_prints_units(monkeypatch, capsys, tmp_path):
    import seatmoo.robust.design as module
    from seatmoo.cli import build_parser, main

    args = build_parser().parse_args(
        ["robust", "design", "--group", "R44-I", "--max-stroke", "40", "--quantile", "0.95"]
    )
    assert args.kind == "design" and args.max_stroke == 40.0 and args.confidence == 0.95
    seen = {}

    def fake(group, **kw):
        seen.update(kw, group=group)
        return _result(_verified_table())

    monkeypatch.setattr(module, "robust_design", fake)
    code = main(
        [
            "robust",
            "design",
            "--max-stroke",
            "40",
            "--n-jobs",
            "1",
            "--store",
            str(tmp_path),
            "--quiet",
        ]
    )
    assert code == 0
    assert seen["max_stroke"] == pytest.approx(0.040) and seen["group"] == "R44-I"
    out = capsys.readouterr().out
    assert "d_s 1.1 mm" in out and "SEAT 0.580" in out and "39.9 mm" in out
    code = main(["robust", "design", "--max-stroke", "0.04", "--store", str(tmp_path)])
    assert code == 2
    assert "mm" in capsys.readouterr().err


@pytest.mark.slow
def test_robust_design_end_to_end_on_a_coarse_grid(tmp_path):
    store = ResultStore(tmp_path, quiet=True)
    options = {"levels": 3, "n_train": 20, "n_verify": 60, "n_screen": 5, "n_jobs": 2}
    result = robust_design("R44-I", max_stroke=0.040, store=store, progress=False, **options)
    table = result.to_pandas()
    meets = table[table.meets_budget]
    assert len(meets) and result.selected.seat == meets.seat.min()
    assert (meets.rs_quantile_ucb <= 0.040).all() and table.selected.sum() == 1
    # the verified numbers are those of verify on the verification draws
    direct = verify(
        result.selected[list(VARIABLES)].to_numpy(dtype=float)[None],
        result.verify_set,
        limit=0.040,
        n_jobs=2,
        progress=False,
    )
    assert direct.seat[0] == result.selected.seat
    assert direct.rs_quantile_ucb[0] == result.selected.rs_quantile_ucb
    check_disjoint(result.train_set, result.verify_set)
    n_runs = len(store.runs())
    again = robust_design("R44-I", max_stroke=0.040, store=store, progress=False, **options)
    assert len(store.runs()) == n_runs  # every stage reused
    pd.testing.assert_series_equal(again.selected, result.selected)


def test_a_paired_set_repeats_axis_values_but_not_scenarios():
    # draws share seeds or masses legitimately; the same (mass, seed) twice counts twice
    s = ScenarioSet({"child_mass": [9.0, 12.0], "seed": [1, 1]}, paired=True)
    assert len(s) == 2
    with pytest.raises(ValueError, match="holds the scenario .* twice"):
        ScenarioSet({"child_mass": [9.0, 9.0], "seed": [1, 1]}, paired=True)


# ------------------------------------------------------------------- outside check
#: Grid of the outside check: the 7^4 grid of the default (5^4 keeps the test near a
#: minute on 2 cores while the nominal front and the robust front still differ).
OUTSIDE_LEVELS = 5


@pytest.mark.slow
def test_selected_design_keeps_its_budget_on_outside_draws(tmp_path):
    """The acceptance of the verified design on draws no stage of the design saw.

    ``robust_design`` at its default draws (60 training, 150 verification) on a coarser
    grid, then the selected design and the nominal front's best design under the same
    verified criterion on 100 further draws (their own seed, disjoint from both sets).
    """
    store = ResultStore(tmp_path, quiet=True)
    options = {"n_jobs": 2, "progress": False}
    result = robust_design(
        "R44-I", max_stroke=0.040, levels=OUTSIDE_LEVELS, store=store, **options
    )
    selected = result.selected
    assert selected is not None and selected.rs_quantile_ucb <= 0.040
    seeds = [s.values["seed"] for s in (*result.train_set, *result.verify_set)]
    outside = ScenarioSet.sample("R44-I", 100, seed=2026, exclude=seeds)
    check_disjoint(result.train_set, outside)
    check_disjoint(result.verify_set, outside)

    # the nominal (paper) front of the same grid, judged by the same verified criterion
    nominal = store.grid(levels=OUTSIDE_LEVELS, **options).front()
    nominal = nominal[nominal["rs"] <= 0.040]
    judged = verify(nominal[list(VARIABLES)], result.verify_set, limit=0.040, **options)
    judged = judged[(judged["status"] == "ok") & (judged["rs_quantile_ucb"] <= 0.040)]
    best_nominal = judged.loc[judged["seat"].idxmin()]

    # the paper's own pick: lowest nominal SEAT with RS <= 40 mm on its one record
    paper_pick = nominal.loc[nominal["seat"].idxmin()]
    X = np.array(
        [
            selected[list(VARIABLES)].to_numpy(float),
            best_nominal[list(VARIABLES)].to_numpy(float),
            paper_pick[list(VARIABLES)].to_numpy(float),
        ]
    )
    per = verify_run(X, outside, **options).scenario_table
    seat = per["seat"].to_numpy().reshape(3, 100)
    rs = per["rs"].to_numpy().reshape(3, 100)
    # the budget: at most 5 % of draws over 40 mm with 95 % confidence; with exactly 5 %,
    # 10 or more of 100 outside draws exceed with probability 0.028 (binomial), so 9 is
    # the acceptance and a true exceedance near 5 % would rarely fail it
    assert (rs[0] > 0.040).sum() <= 9
    # the verified mean SEAT (150 draws) against the outside one (100 draws), the issue's
    # acceptance: the draws' SEAT spread (sd ~0.057 on the 7^4 study) gives standard
    # errors of 0.0047 and 0.0057, so 0.01 is about 1.4 standard errors of the
    # difference (the draws are fixed by their seeds: the check passes or fails always)
    assert abs(seat[0].mean() - selected.seat) <= 0.01
    # the paper's pick, judged on one record, breaks the budget on the outside draws
    # (7^4 grid: 41 of 100 over 40 mm); the selection keeps it at a higher SEAT
    assert (rs[2] > 0.040).sum() > 9 and seat[2].mean() < seat[0].mean()
    # the nominal front holds the selected design's neighbours (on the 7^4 grid the
    # selected design itself): judged by the same verified criterion, its best is not
    # clearly better on the outside draws (the paired 95 % interval of nominal minus
    # selected reaches above 0); what the nominal front lacks is the verification
    _, _, hi = mean_interval(seat[1] - seat[0], 0.95)
    assert hi > 0, (seat[1] - seat[0]).mean()
