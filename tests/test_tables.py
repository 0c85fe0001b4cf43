"""Relative error per pair, failed maps, Table 2's distribution columns and the relative-error
figure, on hand-made records with known answers (no workflow run)."""

import math

import pytest

from pcgau import plots
from pcgau.evaluation import relative, tables
from pcgau.io import tablefiles

BASES = ["pcgau", "lb"]  # the reference last

PC = {"dataset": "d", "method": "gt", "basis": "pcgau", "k": 20, "q": 100, "sigma": 0.05, "normalize": True}
PC["geodesics"] = "auto"
LB = {"dataset": "d", "method": "gt", "basis": "lb", "k": 20, "q": None, "sigma": None, "normalize": None}
LB["geodesics"] = None

# (source, target, AGE PC-GAU, AGE LB, RE, ratio, failed basis)
CASES = [
    ("a", "b", 1.0, 2.0, -0.5, 2.0, "lb"),  # LB's AGE is 2 x PC-GAU's
    ("b", "a", 3.0, 2.0, 0.5, 1.5, None),  # exactly 1.5 x: not above the threshold
    ("c", "d", 4.0, 1.0, 3.0, 4.0, "pcgau"),  # PC-GAU at 4 x LB's error
    ("d", "c", 0.0, 0.0, 0.0, 1.0, None),  # two exact maps: RE 0, nothing failed
    ("e", "f", 0.5, 0.0, math.inf, math.inf, "pcgau"),  # LB exact, PC-GAU not
    ("f", "e", 0.0, 0.5, -1.0, math.inf, "lb"),  # PC-GAU exact, LB not
]


def records():
    out = []
    for s, t, a, b, *_ in CASES:
        out += [dict(PC, source=s, target=t, age=a), dict(LB, source=s, target=t, age=b)]
    out += [
        dict(PC, source="g", target="h", age=9.0),  # no LB map of this pair: not compared
        dict(PC, source="h", target="g", age=None),
        dict(LB, source="h", target="g", age=1.0),  # no ground truth
        dict(PC, source="i", target="j", age=math.nan),
        dict(LB, source="i", target="j", age=1.0),
        dict(PC, sigma=0.1, source="a", target="b", age=10.0),
    ]  # another setting, LB's AGE 2.0: failed
    return tables.pair_rows(out)


@pytest.mark.parametrize("s, t, a, b, re, ratio, failed", CASES)
def test_relative_error_ratio_and_failure_of_one_pair(s, t, a, b, re, ratio, failed):
    assert tables.relative_error(a, b) == re
    assert relative.error_ratio(a, b) == ratio
    assert relative.failed_basis(a, b) == failed


@pytest.mark.parametrize("s, t, a, b, re, ratio, failed", CASES)
def test_failed_maps_of_two_bases_are_the_failed_rows(s, t, a, b, re, ratio, failed):
    """failed_maps (Figure 1's and the 3D view's tags) names the basis that failed_basis names,
    against the other one."""
    other = {"pcgau": "lb", "lb": "pcgau"}
    assert relative.failed_maps({"pcgau": a, "lb": b}, "lb") == ({failed: other[failed]} if failed else {})


def test_failed_maps_of_three_bases_as_table_2_counts_them():
    """Each other basis against the reference; the reference against the best other (Table 2's
    failed_<reference>); an unknown AGE left out; no reference AGE: nothing compared."""
    assert relative.failed_maps({"pcgau": 0.3, "toy": 0.12, "lb": 0.1}, "lb") == {"pcgau": "lb"}
    assert relative.failed_maps({"pcgau": 0.05, "toy": 0.3, "lb": 0.1}, "lb") == {"toy": "lb", "lb": "pcgau"}
    assert relative.failed_maps({"pcgau": 0.09, "toy": 0.3, "lb": 0.1}, "lb") == {"toy": "lb"}  # 0.1 < 1.5 x 0.09
    assert relative.failed_maps({"pcgau": None, "toy": 0.3, "lb": 0.1}, "lb") == {"toy": "lb"}
    assert relative.failed_maps({"pcgau": 0.3, "lb": None}, "lb") == {} == relative.failed_maps({"lb": 0.1}, "lb")
    rows = tables.pair_rows(
        [dict(PC, source="a", target="b", age=0.05), dict(LB, source="a", target="b", age=0.1)]
        + [dict(PC, basis="toy", source="a", target="b", age=0.3)]
    )
    t2 = tables.table2(rows, ["pcgau", "toy", "lb"])[0]
    assert (t2["failed_pcgau"], t2["failed_toy"], t2["failed_lb"]) == (0, 1, 1)


def test_failure_threshold_in_terms_of_re():
    """With positive AGEs: PC-GAU failed iff RE > FAIL_RATIO - 1, LB failed iff RE < 1/FAIL_RATIO - 1."""
    r = tables.FAIL_RATIO
    for b in (0.01, 0.3, 2.0):
        for a in (b * x for x in (0.2, 0.6, 1 / r * 0.999, 1 / r * 1.001, 0.9, 1.0, 1.4, r * 0.999, r * 1.001, 4.0)):
            re = tables.relative_error(a, b)
            assert (relative.failed_basis(a, b) == "pcgau") == (re > r - 1)
            assert (relative.failed_basis(a, b) == "lb") == (re < 1 / r - 1)
    assert relative.failed_basis(1.0, 1.0, ratio=1.0) is None and relative.failed_basis(1.1, 1.0, ratio=1.0) == "pcgau"


def test_pair_comparisons_one_row_per_pair_of_both_bases():
    rows = relative.pair_comparisons(records())
    assert all(tuple(r) == relative.comparison_columns(BASES) for r in rows)
    assert all(r["basis"] == "pcgau" and r["reference"] == r["reference_setting"] == "lb" for r in rows)
    main = [r for r in rows if r["sigma"] == 0.05]
    assert {r["setting"] for r in main} == {"pcgau_q100_s0.05_n1"}
    assert [
        (r["source"], r["target"], r["age"], r["age_reference"], r["re"], r["ratio"], r["failed"]) for r in main
    ] == sorted(CASES)
    other = [r for r in rows if r["sigma"] == 0.1]
    assert [(r["source"], r["target"], r["re"], r["ratio"], r["failed"]) for r in other] == [
        ("a", "b", 4.0, 5.0, "pcgau")
    ]


def test_table2_distribution_columns():
    t2 = tables.table2(records())
    columns = tables.table2_columns(BASES)
    assert columns[:6] == ("dataset", "method", "k", "q", "sigma", "normalize")
    assert columns[6:11] == ("geodesics", "pairs", "age_pcgau", "age_lb", "mre")
    assert columns[11:] == ("median_re", "min_re", "max_re", "failed_pcgau", "failed_lb")
    row = [r for r in t2 if r["sigma"] == 0.05][0]
    assert tuple(row) == columns
    assert row["pairs"] == 6
    assert math.isclose(row["age_pcgau"], 8.5 / 6) and math.isclose(row["age_lb"], 5.5 / 6)
    assert row["mre"] == math.inf  # the mean of the six REs: LB alone is exact on e -> f
    # without that pair: the mean over the 5 pairs counted, the exact pair d -> c as RE 0 (it vanished before)
    five = tables.table2([r for r in records() if (r["source"], r["target"]) != ("e", "f")])
    row5 = [r for r in five if r["sigma"] == 0.05][0]
    assert row5["pairs"] == 5 and row5["mre"] == pytest.approx((-0.5 + 0.5 + 3.0 + 0.0 - 1.0) / 5)
    # RE sorted: -1, -0.5, 0, 0.5, 3, inf
    assert row["median_re"] == 0.25 and row["min_re"] == -1.0 and row["max_re"] == math.inf
    assert row["failed_pcgau"] == 2 and row["failed_lb"] == 2
    other = [r for r in t2 if r["sigma"] == 0.1][0]
    assert other["pairs"] == 1 and other["median_re"] == other["min_re"] == other["max_re"] == other["mre"] == 4.0
    assert (other["failed_pcgau"], other["failed_lb"]) == (1, 0)


def test_table2_without_pairs_of_both_bases():
    t2 = tables.table2(tables.pair_rows([dict(PC, source="a", target="b", age=1.0)]), BASES)
    assert t2 == [
        dict(
            dataset="d",
            method="gt",
            k=20,
            q=100,
            sigma=0.05,
            normalize=True,
            geodesics="auto",
            pairs=0,
            age_pcgau=None,
            age_lb=None,
            mre=None,
            median_re=None,
            min_re=None,
            max_re=None,
            failed_pcgau=0,
            failed_lb=0,
        )
    ]


def test_failed_rows_name_each_failed_pair():
    failed = relative.failed_rows(records())
    assert [(r["sigma"], r["source"], r["target"], r["failed"]) for r in failed] == [
        (0.05, "a", "b", "lb"),
        (0.05, "c", "d", "pcgau"),
        (0.05, "e", "f", "pcgau"),
        (0.05, "f", "e", "lb"),
        (0.1, "a", "b", "pcgau"),
    ]
    assert all(r["ratio"] > tables.FAIL_RATIO for r in failed)
    assert relative.failed_summary(records()).startswith("5 failed maps among the 7 pairs compared (PC-GAU 3, LB 2)")


def test_failed_table_written_with_and_without_failures(tmp_path):
    rows = records()
    tablefiles.write_table(
        relative.failed_rows(rows),
        relative.comparison_columns(BASES),
        str(tmp_path / "some"),
        summary=relative.failed_summary(rows),
    )
    back = tablefiles.read_csv(tmp_path / "some.csv")
    assert (
        len(back) == 5 and back[2]["re"] == math.inf and back[2]["ratio"] == math.inf and back[2]["failed"] == "pcgau"
    )
    assert back == relative.failed_rows(rows)
    assert "| e | f |" in (tmp_path / "some.md").read_text()

    fine = tables.pair_rows([dict(PC, source="a", target="b", age=1.0), dict(LB, source="a", target="b", age=1.2)])
    summary = relative.failed_summary(fine)
    assert summary.startswith("No failed map among the 1 pair compared") and "1.5 x the other basis's AGE" in summary
    tablefiles.write_table(
        relative.failed_rows(fine), relative.comparison_columns(BASES), str(tmp_path / "none"), summary=summary
    )
    assert (tmp_path / "none.csv").read_text().splitlines() == [",".join(relative.comparison_columns(BASES))]
    md = (tmp_path / "none.md").read_text()
    assert md.startswith("No failed map among the 1 pair compared") and "| dataset | method |" in md
    page = (tmp_path / "none.html").read_text()
    assert "No failed map among the 1 pair compared" in page and "no rows" not in page
    assert relative.failed_summary([dict(LB, source="a", target="b", age=None)]).startswith(
        "No pair has an AGE for a basis and the reference"
    )


def test_relative_error_figure(tmp_path):
    plots.plot_relative_errors(
        relative.pair_comparisons(records()), tmp_path / "re.png", "RE per pair", tables.FAIL_RATIO
    )
    plots.plot_relative_errors([], tmp_path / "empty.png", "RE per pair", tables.FAIL_RATIO)
    assert (tmp_path / "re.png").stat().st_size > 10_000 and (tmp_path / "empty.png").stat().st_size > 1000


def test_three_bases_one_column_group_each_against_the_reference():
    """A third basis (registered here, with a parameter q of its own) gets its own columns in
    Tables 1 and 2, its own RE against the reference, and its failures; the shared parameter
    name is prefixed by the basis."""
    from pcgau import registry

    toy = registry.Basis(
        "toy3",
        "Toy",
        "tab:green",
        lambda shape, k, q=5: None,
        params=(registry.Param("q", 5, "a parameter named like PC-GAU's", config=("bases", "toy3", "q"), slug="_q"),),
    )
    TOY = {"dataset": "d", "method": "gt", "basis": "toy3", "k": 20, "q": 7}
    ages = {("a", "b"): (1.0, 2.0, 4.0), ("b", "a"): (2.0, 2.0, 1.0)}  # PC-GAU, LB, toy
    with registry.registered(toy):
        out = []
        for (s, t), (a, b, c) in ages.items():
            out += [
                dict(PC, source=s, target=t, age=a),
                dict(LB, source=s, target=t, age=b),
                dict(TOY, source=s, target=t, age=c),
            ]
        bases = ["pcgau", "toy3", "lb"]
        rows = tables.pair_rows(out, bases)
        assert {r["setting"] for r in rows} == {"pcgau_q100_s0.05_n1", "lb", "toy3_q7"}
        assert tables.param_columns(bases) == [
            ("pcgau_q", "pcgau", "q"),
            ("sigma", "pcgau", "sigma"),
            ("normalize", "pcgau", "normalize"),
            ("geodesics", "pcgau", "geodesics"),
            ("toy3_q", "toy3", "q"),
        ]
        [row] = tables.table2(rows, bases)
        assert tuple(row) == tables.table2_columns(bases)
        assert (row["pcgau_q"], row["toy3_q"], row["pairs"]) == (100, 7, 2)
        assert (row["age_pcgau"], row["age_toy3"], row["age_lb"]) == (1.5, 2.5, 2.0)
        assert row["mre_pcgau"] == (-0.5 + 0.0) / 2 and row["mre_toy3"] == (1.0 - 0.5) / 2
        assert (row["max_re_toy3"], row["min_re_toy3"]) == (1.0, -0.5)
        # toy failed on (a, b) (4 > 1.5 x 2); LB against the best other basis on both: (a, b) 2 > 1.5 x 1 (PC-GAU),
        # (b, a) 2 > 1.5 x 1 (toy)
        assert (row["failed_pcgau"], row["failed_toy3"], row["failed_lb"]) == (0, 1, 2)
        comparisons = relative.pair_comparisons(rows, bases)
        assert [(r["basis"], r["source"], r["re"], r["failed"]) for r in comparisons] == [
            ("pcgau", "a", -0.5, "lb"),
            ("pcgau", "b", 0.0, None),
            ("toy3", "a", 1.0, "toy3"),
            ("toy3", "b", -0.5, "lb"),
        ]
        assert "(PC-GAU 0, Toy 1, LB 2)" in relative.failed_summary(rows, bases)
        shapes = [
            dict(PC, shape="a", egdc=0.8, mgd=1.1, dis=9.0),
            dict(LB, shape="a", egdc=0.7, mgd=1.4, dis=5.0),
            dict(TOY, shape="a", egdc=0.5, mgd=2.0, dis=1.0),
        ]
        [t1] = tables.table1(tables.shape_rows(shapes, bases), bases)
        assert tuple(t1) == tables.table1_columns(bases)
        assert (t1["shapes"], t1["egdc_pcgau"], t1["egdc_toy3"], t1["egdc_lb"], t1["mgd_toy3"]) == (
            1,
            0.8,
            0.5,
            0.7,
            2.0,
        )


def test_table2_shows_the_coverage_beside_the_error_for_partial_pairs():
    whole = [dict(r, coverage=1.0) for r in records()]
    assert not tables.has_partial(whole) and "coverage" not in tables.table2(whole)[0]
    part = [dict(r, coverage=0.5 if r["source"] in "ab" else 1.0) for r in records()]
    columns = tables.table2_columns(BASES, partial=True)
    assert tables.has_partial(part) and columns[7:10] == ("pairs", "coverage", "age_pcgau")
    row = [r for r in tables.table2(part) if r["sigma"] == 0.05][0]
    assert tuple(row) == columns and math.isclose(row["coverage"], (2 * 0.5 + 4 * 1.0) / 6)
