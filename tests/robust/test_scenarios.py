"""Scenario sets and the child-mass presets (against the WHO weight-for-age tables)."""

import numpy as np
import pytest

from seatmoo.children import (
    GROUPS,
    child_mass_quantile,
    child_masses,
    lms_quantile,
    who_weight_for_age,
)
from seatmoo.excitation import Excitation, band_limited_noise
from seatmoo.presets import PAPER_RMS
from seatmoo.robust.scenarios import SHELL_MASS, ScenarioSet
from seatmoo.simulation import simulate

# Published WHO values: (sex, month, median M [kg], -2 SD [kg], +2 SD [kg]).
# Months 12, 36 and 48: WHO Child Growth Standards 2006, "Weight-for-age, birth to 5
# years (z-scores)", columns SD0, SD2neg, SD2 (rounded to 0.1 kg in the published table).
# Month 72: WHO Reference 2007, weight-for-age 5-10 years (z-scores), same columns
# (given to 1 g). The tolerance is half the last published digit.
WHO_PUBLISHED = [
    ("male", 12, 9.6, 7.7, 12.0, 0.05),
    ("female", 12, 8.9, 7.0, 11.5, 0.05),
    ("male", 36, 14.3, 11.3, 18.3, 0.05),
    ("female", 48, 16.1, 12.3, 21.5, 0.05),
    ("male", 48, 16.3, 12.7, 21.2, 0.05),
    ("male", 72, 20.514, 15.870, 27.129, 0.0005),
    ("female", 72, 20.164, 15.274, 27.845, 0.0005),
]


@pytest.fixture(scope="module")
def base():
    return band_limited_noise(duration=20.0, fs=200.0, rms=PAPER_RMS, seed=1)


@pytest.mark.parametrize(("sex", "month", "median", "minus2", "plus2", "tol"), WHO_PUBLISHED)
def test_lms_quantiles_against_published_who_columns(sex, month, median, minus2, plus2, tol):
    t = who_weight_for_age()
    row = t[(t["sex"] == sex) & (t["month"] == month)].iloc[0]
    q = lms_quantile(row["L"], row["M"], row["S"], [-2.0, 0.0, 2.0])
    np.testing.assert_allclose(q, [minus2, median, plus2], atol=tol)


def test_table_covers_birth_to_ten_years():
    t = who_weight_for_age()
    for sex in ("male", "female"):
        months = t[t["sex"] == sex]["month"].to_numpy()
        assert np.array_equal(months, np.arange(121))


def test_group_quantiles_of_a_one_month_group_are_the_mixture_of_both_sexes():
    # a group of one month: its median is between the boys' and the girls' medians, and
    # the CDF at it averages the two LMS CDFs to 1/2 (checked with scipy's normal CDF)
    from scipy.stats import norm

    from seatmoo.children import ChildGroup

    g = ChildGroup("one month", (36, 36), (0.0, np.inf), "test")
    med = child_mass_quantile(g, 0.5)
    t = who_weight_for_age()
    rows = t[t["month"] == 36]

    def cdf(w):
        z = ((w / rows["M"]) ** rows["L"] - 1) / (rows["L"] * rows["S"])
        return norm.cdf(z).mean()

    # the mass is rounded to a milligram: the median lies within half of one of it (the
    # root finder's 1e-12 kg is far inside)
    assert cdf(med - 0.5e-6) <= 0.5 <= cdf(med + 0.5e-6)
    assert rows["M"].min() < med < rows["M"].max()


def test_group_masses_are_the_same_on_any_processor():
    # the quantiles' last bits depend on the processor; rounded to a milligram they do
    # not (these values, to the milligram, are any processor's: each lies more than
    # 5e-9 kg from a rounding boundary, the solver's spread is below 1e-12 kg)
    from seatmoo.children import MASS_DECIMALS

    assert MASS_DECIMALS == 6
    masses, _ = child_masses("R44-I", 5)
    assert masses.tolist() == [9.885364, 11.332041, 12.67509, 14.076922, 15.968335]
    masses, _ = child_masses("R44-0+", 5)
    assert masses.tolist() == [4.383533, 6.684162, 7.9334, 8.952929, 10.25413]


def test_group_presets_lie_inside_their_mass_limits_and_weigh_one():
    for name, group in GROUPS.items():
        masses, weights = child_masses(name, 7)
        lo, hi = group.mass_limits
        assert (masses > lo).all() and (masses < hi).all()
        assert np.all(np.diff(masses) > 0)
        assert weights.sum() == pytest.approx(1.0, abs=1e-15)
    # R44 group I (9-18 kg, 9-47 months): the median child is near the WHO median at
    # the middle of the range (28 months: boys 12.9 kg, girls 12.3 kg)
    median = child_mass_quantile("R44-I", 0.5)
    assert 12.0 < median < 13.3


def test_explicit_levels_weigh_their_probability_bands():
    masses, weights = child_masses("R44-II", levels=[0.1, 0.5, 0.9])
    np.testing.assert_allclose(weights, [0.3, 0.4, 0.3], atol=1e-15)
    assert masses[1] == pytest.approx(child_mass_quantile("R44-II", 0.5)[()])


def test_bad_groups_and_levels_are_refused():
    with pytest.raises(ValueError, match="group must be one of"):
        child_masses("R44-IV", 3)
    with pytest.raises(ValueError, match="n must be"):
        child_masses("R44-I", 0)
    with pytest.raises(ValueError, match="between 0 and 1"):
        child_mass_quantile("R44-I", [0.0, 0.5])
    with pytest.raises(ValueError, match="increasing"):
        child_masses("R44-I", levels=[0.5, 0.2])


def test_product_builds_every_combination(base):
    s = ScenarioSet.product(child_mass=[10.0, 14.0], seed=[1, 2, 3], excitation=base)
    assert len(s) == 6
    table = s.to_pandas()
    assert list(table["child_mass"]) == [10.0] * 3 + [14.0] * 3  # first axis slowest
    assert list(table["seed"]) == [1, 2, 3] * 2
    np.testing.assert_allclose(table["m"], SHELL_MASS + table["child_mass"])
    assert table["weight"].sum() == pytest.approx(1.0)
    assert len(s.records) == 3 and len(s.param_sets) == 2  # shared records (CRN)
    sc = s[4]
    assert sc.params.m == SHELL_MASS + 14.0
    # the scenario's record is the base noise regenerated with its seed
    expected = band_limited_noise(duration=20.0, fs=200.0, rms=PAPER_RMS, seed=2)
    assert np.array_equal(sc.excitation.acceleration, expected.acceleration)
    assert s[0].excitation is base  # seed 1 is the base record itself


def test_weights_per_axis_multiply(base):
    s = ScenarioSet.product(
        child_mass=[10.0, 14.0], seed=[1, 2], weights={"child_mass": [3, 1]}, excitation=base
    )
    np.testing.assert_allclose(s.weights, [0.375, 0.375, 0.125, 0.125])
    s = ScenarioSet.product(child_mass=[10.0, 14.0], weights=[1, 3], excitation=base)
    np.testing.assert_allclose(s.weights, [0.25, 0.75])


def test_one_scenario_simulates_alone_like_the_batch(base):
    s = ScenarioSet.product(child_mass=[9.0, 15.0], seed=[1, 4], excitation=base)
    X = np.array([[1.393e-3, 2.1e-3, 4.357e-3, 12.0], [2.5e-3, -5e-3, 1e-3, 30.0]])
    table = s.simulate(X, levelling="fixed")
    for sc in s:
        alone = simulate(X, sc.excitation, sc.params, levelling="fixed")
        rows = table[table["scenario"] == sc.index]
        assert np.array_equal(rows["seat"].to_numpy(), alone["seat"].to_numpy())
        assert np.array_equal(rows["rs"].to_numpy(), alone["rs"].to_numpy())


def test_for_group_uses_the_who_preset(base):
    s = ScenarioSet.for_group("R44-I", 3, seeds=[1, 2], excitation=base)
    masses, _ = child_masses("R44-I", 3)
    np.testing.assert_allclose(sorted(set(s.to_pandas()["child_mass"])), masses)
    rebuilt = ScenarioSet.from_config(s.to_config())
    assert rebuilt.to_config() == s.to_config()


def test_excitation_axis_takes_records(base):
    other = band_limited_noise(duration=20.0, fs=200.0, rms=0.5, seed=9)
    s = ScenarioSet.product(record=[base, other], child_mass=[12.0])
    assert s[1].excitation is other


def test_bad_scenario_sets_are_refused(base):
    with pytest.raises(ValueError, match="child_mass values must be finite and > 0"):
        ScenarioSet.product(child_mass=[10.0, 0.0], excitation=base)
    with pytest.raises(ValueError, match="child_mass values must be finite and > 0"):
        ScenarioSet.product(child_mass=[-3.0], excitation=base)
    with pytest.raises(ValueError, match="unknown scenario axes"):
        ScenarioSet.product(road=[1], excitation=base)
    with pytest.raises(ValueError, match="weights must be finite and > 0"):
        ScenarioSet.product(child_mass=[10.0, 12.0], weights=[0, 0], excitation=base)
    with pytest.raises(ValueError, match="weights must be finite and > 0"):
        ScenarioSet.product(child_mass=[10.0, 12.0], weights=[1, -1], excitation=base)
    with pytest.raises(ValueError, match="one per scenario"):
        ScenarioSet.product(child_mass=[10.0, 12.0], weights=[1], excitation=base)
    with pytest.raises(ValueError, match="seed values"):
        ScenarioSet.product(seed=[1.5], excitation=base)
    with pytest.raises(ValueError, match="shell_mass"):
        ScenarioSet.product(child_mass=[10.0], shell_mass=0.0, excitation=base)
    faster = band_limited_noise(duration=20.0, fs=400.0, rms=1.0, seed=1)
    with pytest.raises(ValueError, match="one sampling rate and length"):
        ScenarioSet.product(record=[base, faster])
    measured = Excitation.from_array(base.acceleration, base.fs, name="measured")
    with pytest.raises(ValueError, match="seed axis needs"):
        ScenarioSet.product(seed=[1, 2], excitation=measured)
    with pytest.raises(ValueError, match="speed axis needs a road base excitation"):
        ScenarioSet.product(speed=[10.0], excitation=base)
    with pytest.raises(ValueError, match="road_class values"):
        ScenarioSet.product(road_class=["Z"], excitation=base)


def test_road_axes_regenerate_the_car_floor_record():
    from seatmoo.excitation.road import iso8608_profile
    from seatmoo.excitation.vehicle import QuarterCar

    car = QuarterCar()
    duration, fs = 20.0, 200.0
    base = car.floor_excitation(iso8608_profile("B", length=10.0 * duration, seed=1), 10.0, fs)
    s = ScenarioSet.product(
        road_class=["B", "C"],
        speed=[10.0, 25.0],
        seed=[1, 3],
        child_mass=[12.0],
        excitation=base,
    )
    assert len(s) == 8 and len(s.records) == 8
    for sc in s:
        v = sc.values
        profile = iso8608_profile(v["road_class"], length=v["speed"] * duration, seed=v["seed"])
        expected = car.floor_excitation(profile, v["speed"], fs)
        assert np.array_equal(sc.excitation.acceleration, expected.acceleration)
        assert sc.excitation.n_samples == base.n_samples


def test_two_measured_records_of_one_name_are_two_scenario_sets():
    # a measured record's spec is its name only: the set's configuration (and so its
    # run id) must hold the samples' fingerprint, or a stored robust run on one file
    # would be reused for another file of the same name
    from seatmoo.robust.scenarios import record_json

    rng = np.random.default_rng(5)
    one, other = (Excitation(rng.normal(size=2000), 200.0, name="floor") for _ in range(2))
    configs = [
        ScenarioSet({"child_mass": [9.0, 13.0]}, None, None, e).to_config() for e in (one, other)
    ]
    assert configs[0] != configs[1]
    assert configs[0]["excitation"]["sha256"] == one.fingerprint()
    assert configs[0]["excitation"]["fs"] == 200.0
    assert configs[0]["excitation"]["rms"] == pytest.approx(np.sqrt(np.mean(one.acceleration**2)))
    axis = [ScenarioSet({"record": [e]}).to_config()["axes"]["record"] for e in (one, other)]
    assert axis[0] != axis[1]
    # a regenerable record keeps its spec as it was (the ids of stored runs unchanged)
    noise = Excitation.from_spec(
        {"kind": "band_limited_noise", "duration": 8.0, "fs": 200.0, "band": [0.5, 40.0],
         "rms": 1.0, "seed": 1}
    )  # fmt: skip
    assert record_json(noise) == noise.to_spec()
