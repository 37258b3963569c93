"""swarm_studies.experiments: the variants of the sweep and the acceptance table from run rows (no runs needed)."""
from swarm_studies import experiments


def _row(method, shape, n, seed, err, viable_after, dispersion="slide", placement="cluster", tv=5.0, e30=0.01):
    return {"method": method, "dispersion": dispersion, "placement": placement, "shape": shape, "robots": n,
            "seed": seed, "final_com_error_m": err, "viable_after_dispersion_s": viable_after, "time_to_viable_s": tv,
            "com_error_30s_m": e30}


def test_potential_runs_both_dispersions_from_both_placements_by_default():
    v = experiments.variants(["potential", "potential-refine", "oddrugs"])
    assert [x for x in v if x[0] == "potential"] == [("potential", d, p) for d in ("slide", "step")
                                                     for p in ("cluster", "near")]
    assert [x for x in v if x[0] != "potential"] == [
        ("potential-refine", "slide", "cluster"), ("oddrugs", experiments.NO_DISPERSION, "cluster")]
    assert experiments.variants(["potential"], ["step"], ["near"]) == [("potential", "step", "near")]
    names = {experiments.run_name(experiments.Case(*x, "cross", 5, 0)) for x in v}
    assert len(names) == len(v)                                       # one bag name per variant
    assert "potential-step-near-cross-n5-s0" in names and "oddrugs-cross-n5-s0" in names


def test_acceptance_marks_each_criterion_and_gives_eq1s_bound(tmp_path, monkeypatch):
    monkeypatch.setattr(experiments, "EQ_STARTS", 4)
    rows = [_row("potential", "square", 3, s, 0.17 + 0.001 * s, 8.0, e30=0.2) for s in range(2)]
    rows += [_row("potential", "square", 3, s, 0.02, 3.0, dispersion="step", placement="near", tv=4.0 + s,
                  e30=0.025) for s in range(2)]
    rows += [_row("potential-refine", "square", 3, s, 0.002, 8.0) for s in range(2)]
    rows += [_row("potential", "circle", 3, 0, 0.004, None, tv=None, e30=None)]         # never viable
    out = tmp_path / "acceptance.md"
    experiments.write_acceptance(rows, out, seeds=2)
    text = out.read_text()
    cells = {tuple(c.strip() for c in ln.split("|")[1:5]): [c.strip() for c in ln.split("|")[5:-1]]
             for ln in text.splitlines() if ln.startswith(("| square", "| circle"))}
    slide = cells[("square", "3", "slide", "cluster")]
    assert slide[:5] == ["5 ✓", "20 ✗", "✗", "8 ✓", "17.1 ✗"]           # worst seed of each
    assert float(slide[5]) > 10                                       # Eq. 1's slide cannot settle near the CoM here
    step = cells[("square", "3", "step", "near")]
    assert step[:5] == ["5 ✓", "2.5 ✓", "✓", "3 ✓", "2 ✓"]
    circle = cells[("circle", "3", "slide", "cluster")]
    assert circle[:5] == ["never ✗", "no support ✗", "✗", "never ✗", "0.4 ✓"]
    assert "| step | near | 1 of 1 |" in text and "| slide | cluster | 0 of 2 |" in text
    assert "| square | 3 | 0.2 ✓ |" in text                           # potential-refine's 5 mm
    assert "This project's criteria: 5 of 7 met." in text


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
    assert resilience.run_offline(["potential-refine"], ["circle"], 1, 1, tmp_path) == 0
    rows = list(csv.DictReader(open(tmp_path / "resilience-offline.csv")))
    assert [(r["scenario"], r["adaptation"]) for r in rows] == [("remove 1", "on"), ("remove 1", "off")]
    on, off = (100 * float(r["com_error_120s_m"]) for r in rows)
    assert f"| potential-refine | remove 1 | {on:.2f} / {off:.2f} |" in (tmp_path / "resilience-offline.md").read_text()
    assert all(int(r["live_not_carrying"]) >= 0 and float(r["live_com_error_120s_m"]) >= 0 for r in rows)


def test_a_resilience_cell_says_when_live_robots_do_not_carry():
    from swarm_studies.resilience import _cell
    r = {"viable_again_s": 2.0, "com_error_60s_m": 0.01, "com_error_120s_m": 0.0016, "live_not_carrying": 1,
         "live_com_error_120s_m": 0.054}
    assert _cell(r) == "2.0 / 1.00 / 0.16 (1 live not carrying: 5.40 over all live)"
    assert _cell({**r, "live_not_carrying": 0}) == "2.0 / 1.00 / 0.16"
