"""swarm_studies.experiments: the variants of the sweep and the acceptance table from run rows (no runs needed)."""
from swarm_studies import experiments


def _row(method, shape, n, seed, err, viable_after, dispersion="slide", placement="cluster", tv=5.0, e30=0.01,
         live_tv=None, live_e30=None):
    return {"method": method, "dispersion": dispersion, "placement": placement, "shape": shape, "robots": n,
            "seed": seed, "final_com_error_m": err, "viable_after_dispersion_s": viable_after, "time_to_viable_s": tv,
            "com_error_30s_m": e30, "live_time_to_viable_s": tv if live_tv is None else live_tv,
            "live_com_error_30s_m": e30 if live_e30 is None else live_e30}


def test_potential_runs_every_dispersion_from_the_cluster_and_all_round_by_default():
    v = experiments.variants(["potential", "potential-refine", "oddrugs"])
    assert [x for x in v if x[0] == "potential"] == [("potential", d, p) for d in ("slide", "step", "continuous")
                                                     for p in ("cluster", "around")]
    assert [x for x in v if x[0] != "potential"] == [
        ("potential-refine", "slide", "cluster"), ("oddrugs", experiments.NO_DISPERSION, "cluster")]
    assert experiments.variants(["potential"], ["step"], ["near"]) == [("potential", "step", "near")]
    names = {experiments.run_name(experiments.Case(*x, "cross", 5, 0)) for x in v}
    assert len(names) == len(v)                                       # one bag name per variant
    assert "potential-step-around-cross-n5-s0" in names and "oddrugs-cross-n5-s0" in names


def test_acceptance_counts_the_claims_with_both_metrics_and_gives_eq1s_bound(tmp_path, monkeypatch):
    monkeypatch.setattr(experiments, "EQ_STARTS", 4)
    # the slide: viable by 5 s, 20 cm at 30 s with either metric
    rows = [_row("potential", "square", 3, s, 0.17 + 0.001 * s, 8.0, e30=0.2) for s in range(2)]
    # the step: a robot mid-step drops out of the carriers (no support at 30 s), every live robot counts: 2.5 cm;
    # seed 4 (held out) meets the claims, seed 5 (held out) is viable too late by the paper's metric
    rows += [_row("potential", "square", 3, s, 0.02, 3.0, dispersion="step", placement="around", tv=4.0,
                  e30=None, live_tv=4.0 if s != 5 else 12.0, live_e30=0.025) for s in (0, 4, 5)]
    rows += [_row("potential-refine", "square", 3, s, 0.002, 8.0) for s in range(2)]
    rows += [_row("potential", "circle", 3, 0, 0.004, None, tv=None, e30=None)]         # never viable
    out = tmp_path / "acceptance.md"
    experiments.write_acceptance(rows, out, seeds=6)
    text = out.read_text()
    cells = {tuple(c.strip() for c in ln.split("|")[1:5]): [c.strip() for c in ln.split("|")[5:-1]]
             for ln in text.splitlines() if ln.startswith(("| square", "| circle")) and ln.count("|") > 8}
    slide = cells[("square", "3", "slide", "cluster")]
    assert slide[:7] == ["0/2", "0/2", "5.0", "20.00 [20.00]", "20.00 [20.00]", "17.05 [17.10]", "0/2"]
    assert float(slide[7]) > 10                                       # Eq. 1's slide cannot settle near the CoM here
    step = cells[("square", "3", "step", "around")]
    assert step[:7] == ["2/3", "0/3", "12.0", "2.50 [2.50]", "no support", "2.00 [2.00]", "3/3"]
    circle = cells[("circle", "3", "slide", "cluster")]
    assert circle[:7] == ["0/1", "0/1", "never", "no support", "no support", "0.40 [0.40]", "0/1"]
    assert "| step | around | 2 of 3 | 0 of 3 | 3 of 3 | 1 of 2 |" in text      # held out: seeds 4 and 5
    assert "| square | 3 | cluster | 2/2 | 0.20 [0.20] |" in text                 # potential-refine's 5 mm


def test_viable_again_counts_from_the_event_to_viability_for_good():
    import numpy as np

    from swarm_studies.resilience import viable_again
    t = np.arange(0, 10.0, 1.0)
    v = np.array([0, 1, 1, 0, 0, 1, 0, 1, 1, 1], bool)
    assert viable_again(t, v, 2.0) == 5.0                  # not viable at 3, 4 and 6; for good from 7
    assert viable_again(t, np.ones(10, bool), 2.0) == 0.0
    assert viable_again(t, np.r_[np.ones(9, bool), False], 2.0) is None


def test_the_offline_resilience_study_writes_both_variants_of_every_case(tmp_path, monkeypatch):
    """``swarm-experiments --resilience --offline`` on a cut-down grid (one method, payload and fault, 40 s): a row
    with the adaptation on and one with it off, and the table's cell from them."""
    import csv

    from swarm_studies import resilience
    monkeypatch.setattr(resilience, "OFFLINE_SCENARIOS", ("remove 1",))
    monkeypatch.setattr(resilience, "DURATION", 40.0)
    assert resilience.run_offline(["potential-refine"], ["circle"], 1, "local:1", tmp_path) == 0
    rows = list(csv.DictReader(open(tmp_path / "resilience-offline.csv")))
    assert [(r["scenario"], r["adaptation"]) for r in rows] == [("remove 1", "on"), ("remove 1", "off")]
    on, off = (100 * float(r["com_error_120s_m"]) for r in rows)
    live_on, live_off = (100 * float(r["live_com_error_120s_m"]) for r in rows)
    cell = f"| potential-refine | remove 1 | {on:.2f} / {off:.2f} (all live: {live_on:.2f} / {live_off:.2f})"
    assert cell in (tmp_path / "resilience-offline.md").read_text()
    text = (tmp_path / "resilience-offline.md").read_text()
    assert resilience.run_offline(["potential-refine"], ["circle"], 1, "local:1", tmp_path, report_only=True) == 0
    assert (tmp_path / "resilience-offline.md").read_text() == text              # the table again from the csv
    assert all(int(r["live_not_carrying"]) >= 0 and float(r["live_com_error_120s_m"]) >= 0 for r in rows)


def test_a_resilience_cell_says_when_live_robots_do_not_carry():
    from swarm_studies.resilience import _cell
    r = {"viable_again_s": 2.0, "com_error_60s_m": 0.01, "com_error_120s_m": 0.0016, "live_not_carrying": 1,
         "live_com_error_120s_m": 0.054}
    assert _cell(r) == "2.0 / 1.00 / 0.16 (1 live not carrying: 5.40 over all live)"
    assert _cell({**r, "live_not_carrying": 0}) == "2.0 / 1.00 / 0.16"


def test_the_offline_sweep_writes_both_metrics_and_its_report_again_from_its_rows(tmp_path, monkeypatch):
    """``swarm-experiments --offline`` (the pure closed loop) on one case: runs-offline.csv has both metrics, and
    ``--report-only`` makes the same acceptance table from that file alone."""
    import csv
    monkeypatch.setattr(experiments, "EQ_STARTS", 4)
    args = ["--offline", "--methods", "potential", "--shapes", "circle", "--sizes", "3", "--seeds", "1",
            "--duration", "31", "--dispersions", "step", "--placements", "around", "--out", str(tmp_path)]
    assert experiments.main(args) == 0
    (row,) = list(csv.DictReader(open(tmp_path / "runs-offline.csv")))
    assert (row["dispersion"], row["placement"], row["bag"]) == ("step", "around", "")
    assert float(row["live_com_error_30s_m"]) >= 0 and float(row["final_live_com_error_m"]) >= 0
    first = (tmp_path / "acceptance.md").read_text()
    assert "| circle | 3 | step | around |" in first and "the pure closed loop" in first
    assert experiments.main(args + ["--report-only"]) == 0
    assert (tmp_path / "acceptance.md").read_text() == first
