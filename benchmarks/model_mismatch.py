"""Model mismatch from run folders: how the MPC's model and the MHE's traction meet each world.

    python benchmarks/model_mismatch.py RUN_FOLDER [RUN_FOLDER ...] [--json FILE]

For each run folder (``adverbnav run`` output, raster or MuJoCo), from ``trajectory.csv``:

- speed tracking: RMS of (true speed - the leg's cap) over the rows at least 3 s into a leg
  where the cap is held (m/s), and the mean true speed there as a share of the cap;
- state estimate: median position error of the MHE against the true rear axle (m);
- traction: per ground material under the car, the MHE's mean theta and the material's own
  traction, friction and rolling resistance (``classes.MATERIALS``: what the raster plant
  uses; the MuJoCo car meets only the friction mu at its tyres and the rolling resistance),
  and what the car showed: the fit true accel = traction x commanded accel - rolling over
  the rows on that material while moving (``-`` where the commands vary too little).
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np
from reporting import write_json

from adverbnav.sim.classes import MATERIALS


def _read(folder: Path) -> dict[str, np.ndarray]:
    with (folder / "trajectory.csv").open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    cols = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    return {k: (v if k == "material" else v.astype(float)) for k, v in cols.items()}


def analyse(folder: Path) -> dict:
    c = _read(folder)
    t, v, cap, leg = c["t"], c["v"], c["speed_cap"], c["leg"]
    start = np.array([t[np.argmax(leg == k)] for k in leg])
    steady = (t - start >= 3.0) & (cap > 0.1)
    err = v[steady] - cap[steady]
    pos = np.hypot(c["x"] - c["x_est"], c["y"] - c["y_est"])
    dv = np.gradient(v, t)
    cmd = c["accel_cmd"]
    per = {}
    for name in sorted(set(c["material"])):
        on = c["material"] == name
        if on.sum() < 20 or name not in MATERIALS:
            continue
        push = on & (np.abs(cmd) > 0.05) & (v > 0.3)
        eff = roll = None
        if push.sum() > 10 and np.ptp(cmd[push]) > 0.3:
            slope, icpt = np.polyfit(cmd[push], dv[push], 1)
            eff, roll = float(slope), float(-icpt)
        m = MATERIALS[name]
        per[name] = {
            "rows": int(on.sum()), "theta_mhe": float(np.mean(c["theta_est"][on])),
            "traction_table": m.traction, "mu": m.mu, "effective_traction": eff,
            "effective_rolling": roll, "rolling_table": m.rolling,
        }  # fmt: skip
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    return {
        "folder": folder.name,
        "success": summary.get("success"),
        "speed_rms_mps": float(np.sqrt(np.mean(err**2))) if len(err) else None,
        "speed_share_of_cap": float(np.mean(v[steady] / cap[steady])) if len(err) else None,
        "mhe_position_median_m": float(np.median(pos)),
        "materials": per,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+", type=Path)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    out = [analyse(f) for f in args.folders]
    for r in out:
        print(f"\n{r['folder']}: success {r['success']}, speed RMS {r['speed_rms_mps']:.3f} m/s "
              f"({100 * r['speed_share_of_cap']:.0f}% of cap), MHE position {r['mhe_position_median_m']:.3f} m")  # fmt: skip
        print(
            f"  {'material':14} {'rows':>5} {'theta MHE':>10} {'table':>6} {'mu':>5} {'fit':>6} {'rolling table/fit':>18}"
        )
        for name, m in r["materials"].items():
            eff = "-" if m["effective_traction"] is None else f"{m['effective_traction']:.2f}"
            roll = "-" if m["effective_rolling"] is None else f"{m['effective_rolling']:.2f}"
            print(f"  {name:14} {m['rows']:5d} {m['theta_mhe']:10.2f} {m['traction_table']:6.2f} "
                  f"{m['mu']:5.2f} {eff:>6} {m['rolling_table']:9.2f}/{roll:>8}")  # fmt: skip
    write_json(args.json, out)


if __name__ == "__main__":
    main()
