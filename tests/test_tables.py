"""Relative error per pair, failed maps, Table 2's distribution columns and the relative-error
figure, on hand-made records with known answers (no workflow run)."""

import math

import pytest

from pcgau import plots, tables

PC = {"dataset": "d", "method": "gt", "basis": "pcgau", "k": 20, "q": 100, "sigma": 0.05, "normalize": True}
LB = {"dataset": "d", "method": "gt", "basis": "lb", "k": 20, "q": None, "sigma": None, "normalize": None}

# (source, target, AGE PC-GAU, AGE LB, RE, ratio, failed basis)
CASES = [
    ("a", "b", 1.0, 2.0, -0.5, 2.0, "lb"),        # LB's AGE is 2 x PC-GAU's
    ("b", "a", 3.0, 2.0, 0.5, 1.5, None),         # exactly 1.5 x: not above the threshold
    ("c", "d", 4.0, 1.0, 3.0, 4.0, "pcgau"),      # PC-GAU at 4 x LB's error
    ("d", "c", 0.0, 0.0, 0.0, 1.0, None),         # two exact maps: RE 0, nothing failed
    ("e", "f", 0.5, 0.0, math.inf, math.inf, "pcgau"),  # LB exact, PC-GAU not
    ("f", "e", 0.0, 0.5, -1.0, math.inf, "lb"),   # PC-GAU exact, LB not
]


def records():
    out = []
    for s, t, a, b, *_ in CASES:
        out += [dict(PC, source=s, target=t, age=a), dict(LB, source=s, target=t, age=b)]
    out += [dict(PC, source="g", target="h", age=9.0),  # no LB map of this pair: not compared
            dict(PC, source="h", target="g", age=None), dict(LB, source="h", target="g", age=1.0),  # no ground truth
            dict(PC, source="i", target="j", age=math.nan), dict(LB, source="i", target="j", age=1.0),
            dict(PC, sigma=0.1, source="a", target="b", age=10.0)]  # another setting, LB's AGE 2.0: failed
    return tables.pair_rows(out)


@pytest.mark.parametrize("s, t, a, b, re, ratio, failed", CASES)
def test_relative_error_ratio_and_failure_of_one_pair(s, t, a, b, re, ratio, failed):
    assert tables.relative_error(a, b) == re
    assert tables.error_ratio(a, b) == ratio
    assert tables.failed_basis(a, b) == failed


def test_failure_threshold_in_terms_of_re():
    """With positive AGEs: PC-GAU failed iff RE > FAIL_RATIO - 1, LB failed iff RE < 1/FAIL_RATIO - 1."""
    r = tables.FAIL_RATIO
    for b in (0.01, 0.3, 2.0):
        for a in (b * x for x in (0.2, 0.6, 1 / r * 0.999, 1 / r * 1.001, 0.9, 1.0, 1.4, r * 0.999, r * 1.001, 4.0)):
            re = tables.relative_error(a, b)
            assert (tables.failed_basis(a, b) == "pcgau") == (re > r - 1)
            assert (tables.failed_basis(a, b) == "lb") == (re < 1 / r - 1)
    assert tables.failed_basis(1.0, 1.0, ratio=1.0) is None and tables.failed_basis(1.1, 1.0, ratio=1.0) == "pcgau"


def test_pair_comparisons_one_row_per_pair_of_both_bases():
    rows = tables.pair_comparisons(records())
    assert all(tuple(r) == tables.COMPARISON_COLUMNS for r in rows)
    main = [r for r in rows if r["sigma"] == 0.05]
    assert [(r["source"], r["target"], r["age_pcgau"], r["age_lb"], r["re"], r["ratio"], r["failed"]) for r in main] == \
        sorted(CASES)
    other = [r for r in rows if r["sigma"] == 0.1]
    assert [(r["source"], r["target"], r["re"], r["ratio"], r["failed"]) for r in other] == [("a", "b", 4.0, 5.0, "pcgau")]


def test_table2_distribution_columns():
    t2 = tables.table2(records())
    assert tables.TABLE2_COLUMNS[:10] == ("dataset", "method", "k", "q", "sigma", "normalize", "pairs", "age_pcgau", "age_lb", "mre")
    assert tables.TABLE2_COLUMNS[10:] == ("median_re", "min_re", "max_re", "failed_pcgau", "failed_lb")
    row = [r for r in t2 if r["sigma"] == 0.05][0]
    assert tuple(row) == tables.TABLE2_COLUMNS
    assert row["pairs"] == 6
    assert math.isclose(row["age_pcgau"], 8.5 / 6) and math.isclose(row["age_lb"], 5.5 / 6)
    assert row["mre"] == (-0.5 + 0.5 + 3.0 - 1.0) / 4  # the paper's mean: pairs with AGE_lb > 0 only
    # RE sorted: -1, -0.5, 0, 0.5, 3, inf
    assert row["median_re"] == 0.25 and row["min_re"] == -1.0 and row["max_re"] == math.inf
    assert row["failed_pcgau"] == 2 and row["failed_lb"] == 2
    other = [r for r in t2 if r["sigma"] == 0.1][0]
    assert other["pairs"] == 1 and other["median_re"] == other["min_re"] == other["max_re"] == other["mre"] == 4.0
    assert (other["failed_pcgau"], other["failed_lb"]) == (1, 0)


def test_table2_without_pairs_of_both_bases():
    t2 = tables.table2(tables.pair_rows([dict(PC, source="a", target="b", age=1.0)]))
    assert t2 == [dict(dataset="d", method="gt", k=20, q=100, sigma=0.05, normalize=True, pairs=0, age_pcgau=None,
                       age_lb=None, mre=None, median_re=None, min_re=None, max_re=None, failed_pcgau=0, failed_lb=0)]


def test_failed_rows_name_each_failed_pair():
    failed = tables.failed_rows(records())
    assert tables.FAILED_COLUMNS == tables.COMPARISON_COLUMNS
    assert [(r["sigma"], r["source"], r["target"], r["failed"]) for r in failed] == [
        (0.05, "a", "b", "lb"), (0.05, "c", "d", "pcgau"), (0.05, "e", "f", "pcgau"), (0.05, "f", "e", "lb"),
        (0.1, "a", "b", "pcgau")]
    assert all(r["ratio"] > tables.FAIL_RATIO for r in failed)
    assert tables.failed_summary(records()).startswith("5 failed maps among the 7 pairs compared (PC-GAU 3, LB 2)")


def test_failed_table_written_with_and_without_failures(tmp_path):
    rows = records()
    tables.write_table(tables.failed_rows(rows), tables.FAILED_COLUMNS, str(tmp_path / "some"), summary=tables.failed_summary(rows))
    back = tables.read_csv(tmp_path / "some.csv")
    assert len(back) == 5 and back[2]["re"] == math.inf and back[2]["ratio"] == math.inf and back[2]["failed"] == "pcgau"
    assert back == tables.failed_rows(rows)
    assert "| e | f |" in (tmp_path / "some.md").read_text()

    fine = tables.pair_rows([dict(PC, source="a", target="b", age=1.0), dict(LB, source="a", target="b", age=1.2)])
    summary = tables.failed_summary(fine)
    assert summary.startswith("No failed map among the 1 pairs compared") and "1.5 x the other basis's AGE" in summary
    tables.write_table(tables.failed_rows(fine), tables.FAILED_COLUMNS, str(tmp_path / "none"), summary=summary)
    assert (tmp_path / "none.csv").read_text().splitlines() == [",".join(tables.FAILED_COLUMNS)]
    md = (tmp_path / "none.md").read_text()
    assert md.startswith("No failed map among the 1 pairs compared") and "| dataset | method |" in md
    page = (tmp_path / "none.html").read_text()
    assert "No failed map among the 1 pairs compared" in page and "no rows" not in page
    assert tables.failed_summary([dict(LB, source="a", target="b", age=None)]).startswith("No pair has an AGE for both bases")


def test_relative_error_figure(tmp_path):
    plots.plot_relative_errors(tables.pair_comparisons(records()), tmp_path / "re.png", "RE per pair", tables.FAIL_RATIO)
    plots.plot_relative_errors([], tmp_path / "empty.png", "RE per pair", tables.FAIL_RATIO)
    assert (tmp_path / "re.png").stat().st_size > 10_000 and (tmp_path / "empty.png").stat().st_size > 1000
