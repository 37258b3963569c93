"""swarm_bringup.experiments: the acceptance table from run rows (no runs needed)."""
from swarm_bringup import experiments


def _row(method, shape, n, seed, err, viable_after):
    return {"method": method, "shape": shape, "robots": n, "seed": seed, "final_com_error_m": err,
            "viable_after_dispersion_s": viable_after}


def test_acceptance_marks_each_criterion_and_gives_eq1s_bound(tmp_path, monkeypatch):
    monkeypatch.setattr(experiments, "EQ_STARTS", 4)
    rows = [_row("potential", "square", 3, s, 0.17 + 0.001 * s, 8.0) for s in range(2)]
    rows += [_row("potential-refine", "square", 3, s, 0.002, 8.0) for s in range(2)]
    rows += [_row("potential", "circle", 3, 0, 0.004, None)]         # never viable
    out = tmp_path / "acceptance.md"
    experiments.write_acceptance(rows, out, seeds=2)
    text = out.read_text()
    lines = {ln.split("|")[1].strip() + ln.split("|")[2].strip(): ln for ln in text.splitlines()
             if ln.startswith("| square") or ln.startswith("| circle")}
    sq = [c.strip() for c in lines["square3"].split("|")[1:-1]]
    assert sq[2:5] == ["8 ✓", "17.1 ✗", "0.2 ✓"]                   # worst seed of each
    assert float(sq[5]) > 10                                         # Eq. 1 cannot settle near the CoM here
    ci = [c.strip() for c in lines["circle3"].split("|")[1:-1]]
    assert ci[2:5] == ["never ✗", "0.4 ✓", "-"]
    assert float(ci[5]) < 3
    assert "3 of 5 criteria met." in text
