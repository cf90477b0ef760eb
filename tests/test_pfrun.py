"""The phasefield command: validated input, history + sidecar + pictures for a short run."""

import json

import pandas as pd
import pytest

from solver.errors import InputError
from solver.pfrun import resolve_phasefield, run_phasefield

SHORT = {"geometry": {"crack": "cross", "a": 0.1, "D": 4.0, "H": 1.0},
         "material": {"nu": 0.45},
         "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.025, "h_over_eps": 0.25},
         "stretches": {"values": [1.005, 1.01]}}


@pytest.mark.parametrize("change, key", [
    ({"fracture": {"sigma_hs": 0.3}}, "sigma_hs"),            # 3σ_hs > σ_ts violated
    ({"fracture": {"eps": 0.2}}, "fracture.eps"),             # ε >= a
    ({"fracture": {"eta": 0.0}}, "fracture.eta"),
    ({"fracture": {"h_over_eps": 0.5}}, "fracture.h_over_eps"),   # h does not resolve ε
    ({"fracture": {"toughness": 1}}, "fracture.toughness"),
    ({"geometry": {"crack": "none"}}, "geometry.crack"),
])
def test_bad_phasefield_input(change, key):
    case = {**SHORT, **{k: {**SHORT.get(k, {}), **v} for k, v in change.items()}}
    with pytest.raises(InputError, match=key):
        resolve_phasefield(case)


def test_short_run_writes_history_fields_and_picture(tmp_path):
    side = run_phasefield(SHORT, tmp_path / "out", progress=None)
    assert side["status"] == "ok"
    df = pd.read_csv(tmp_path / "out" / "history.csv")
    assert list(df.stretch) == pytest.approx([1.005, 1.01])
    assert (df.force > 0).all() and df.force.is_monotonic_increasing
    assert (df.min_z <= 1.0).all() and (df.dissipated_energy >= 0).all()
    saved = json.loads((tmp_path / "out" / "phasefield.json").read_text())
    assert saved["h_paths"] <= 0.25 * 0.025 * 1.5          # the mesh really is that fine there
    assert saved["nucleation"]["delta"] > 0 and saved["irreversibility"] == "strict"
    for name in ("fields.xdmf", "z.png"):
        assert (tmp_path / "out" / name).stat().st_size > 1000
