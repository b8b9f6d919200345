#!/usr/bin/env python3
"""Calibrate granflow's physical parameters against the DEM reference silo.

Fits the scene keys of the yield law, the elastic moduli, the wall
friction and Beverloo's k of the outflow (see PARAMETERS) to the 6 d orifice reference of silo_w40
(config/reference/dem/), by a coordinate search: each run is
`granflow run SCENE --set KEY=VALUE ...` followed by `granflow compare
--json`, and the cost of a run is (docs/calibration.md)

    J = (e_v / 0.20)^2 + (e_Q / 0.10)^2 + (e_phi / 0.02)^2 + (e_s / 0.20)^2

e_v   the time-averaged relative L2 velocity error over the flowing cells
      (compare's overall `velocity_flowing`, windows from --from),
e_Q   the discharge-rate relative error (least-squares slopes, t >= 5 tau),
e_phi the time-averaged mean |phi error| over the interior cells,

e_s   the time-averaged relative L2 stress error over the interior cells,

the first three divided by the targets of issue 4; the stress term (scale
0.20, about the uncalibrated model's error) keeps the fit from buying a
velocity gain with an unphysical stress field (e.g. a near-frictionless
material). J <= 4 when every target is met and the stresses are within 20 %.
Numerical parameters (grid, cfl, discrete interval, relaxation, sweeps) are
never touched. Results are cached by their overrides in WORKDIR/runs.jsonl,
so a rerun (or a longer one) reuses what was already computed.

Python 3 standard library only. Example (from the repository root):

    scripts/calibrate.py --budget 40 --workdir /tmp/calib
    scripts/calibrate.py --evaluate          # the cost at the current defaults
    scripts/calibrate.py --start yield.mu_0=0.4 --only yield.mu_0,walls.mu
    scripts/calibrate.py --set material.rheology=nonlocal --only nonlocal.a,nonlocal.b,yield.mu_0
    scripts/calibrate.py --set dilatancy.enabled=true --only dilatancy.k,dilatancy.phi_c,dilatancy.a_phi
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# key: (lower bound, upper bound, initial step, log scale). The walls' friction
# is one parameter: side walls and base are the same material in the DEM
# (contact friction 0.5), so walls.mu and walls.base_mu move together.
PARAMETERS = {
    "yield.mu_0": (0.25, 0.7, 0.05, False),
    "yield.beta": (0.0, 8.0, 1.0, False),
    "yield.phi_0": (0.50, 0.64, 0.02, False),
    "yield.phi_sep": (0.30, 0.47, 0.04, False),
    "material.bulk_modulus": (500.0, 8000.0, math.log(2.0), True),
    "material.shear_modulus": (250.0, 4000.0, math.log(2.0), True),
    "walls.mu": (0.05, 1.0, 0.1, False),
    # Beverloo's k sets the free-fall arch (docs/model.md); 1.0 .. 2.0 is the range
    # reported for spheres, checked at other widths against LAMMPS. The bound goes
    # to 0.5 so a fit with dilatancy (a looser exit under the same speed cap) can
    # show where it wants k; below 1.0 the result is flagged (docs/calibration.md).
    "orifice.beverloo_k": (0.5, 2.0, 0.2, False),
    # The nonlocal rheology (material.rheology = "nonlocal", docs/model.md):
    # fitted only when named with --only (they do nothing with the local one).
    "nonlocal.a": (0.05, 3.0, math.log(2.0), True),
    "nonlocal.b": (0.05, 5.0, math.log(2.0), True),
    "nonlocal.xi_max": (1.0, 40.0, math.log(2.0), True),
    # Dilatancy (dilatancy.enabled = true, docs/model.md): fitted only when named
    # with --only (they do nothing while it is off).
    "dilatancy.k": (0.0, 16.0, 1.0, False),
    "dilatancy.phi_c": (0.54, 0.64, 0.01, False),
    "dilatancy.a_phi": (0.0, 1.0, 0.05, False),
}
NAMED_ONLY = {"nonlocal.a", "nonlocal.b", "nonlocal.xi_max", "dilatancy.k", "dilatancy.phi_c", "dilatancy.a_phi"}
TIED = {"walls.mu": ["walls.base_mu"]}
TARGETS = {"velocity": 0.20, "discharge": 0.10, "phi": 0.02, "stress": 0.20}


def cost_of(errors):
    return sum((errors[k] / TARGETS[k]) ** 2 for k in TARGETS)


def overrides_of(values):
    sets = []
    for key, value in sorted(values.items()):
        sets.append(f"{key}={value:.6g}")
        for other in TIED.get(key, []):
            sets.append(f"{other}={value:.6g}")
    return sets


def run_id(sets, extra):
    return " ".join(sets + ["|"] + extra)


class Evaluator:
    def __init__(self, args):
        self.args = args
        os.makedirs(args.workdir, exist_ok=True)
        self.cache_file = os.path.join(args.workdir, "runs.jsonl")
        self.cache = {}
        if os.path.exists(self.cache_file):
            with open(self.cache_file) as f:
                for line in f:
                    if line.strip():
                        r = json.loads(line)
                        self.cache[r["id"]] = r
        self.runs = 0

    def cost(self, values):
        sets = overrides_of(values)
        key = run_id(sets, self.args.set + [f"duration={self.args.duration}", f"from={self.args.from_t}"])
        if key in self.cache:  # the cost is recomputed: the weights may have changed since
            r = self.cache[key]
            if r["status"] == "ok":
                r["cost"] = cost_of(r["errors"])
            return r
        a = self.args
        session = os.path.join(a.workdir, "run.h5")
        report = os.path.join(a.workdir, "compare.json")
        cmd = [a.granflow, "run", a.scene, "--duration", str(a.duration), "--out", session, "--quiet"]
        for s in sets + a.set:
            cmd += ["--set", s]
        start = time.time()
        result = {"id": key, "values": values, "sets": sets}
        run = subprocess.run(cmd, capture_output=True, text=True)
        result["wall_seconds"] = round(time.time() - start, 1)
        if run.returncode != 0:
            result.update(status=f"run failed ({run.returncode}): {run.stderr.strip()[-300:]}", cost=math.inf)
        else:
            cmp = [a.granflow, "compare", session, "--dem", a.dem, "--discharge", a.discharge,
                   "--until", str(a.duration), "--from", str(a.from_t), "--json", report]
            c = subprocess.run(cmp, capture_output=True, text=True)
            if c.returncode != 0:
                result.update(status=f"compare failed ({c.returncode}): {c.stderr.strip()[-300:]}", cost=math.inf)
            else:
                with open(report) as f:
                    j = json.load(f)
                m = j["overall"]["metrics"]
                errors = {
                    "velocity": m["velocity_flowing"]["value"],
                    "discharge": j["discharge"]["relative_error"],
                    "phi": m["phi"]["value"],
                    "stress": m["stress"]["value"],
                    "model_rate": j["discharge"]["model_rate"],
                }
                result.update(status="ok", errors=errors, cost=cost_of(errors))
        self.runs += 1
        self.cache[key] = result
        with open(self.cache_file, "a") as f:
            f.write(json.dumps(result) + "\n")
        self.report(result)
        return result

    @staticmethod
    def report(r):
        vals = " ".join(f"{k.split('.')[-1]}={v:.4g}" for k, v in sorted(r["values"].items()))
        if r["status"] != "ok":
            print(f"  {vals}: {r['status']}", flush=True)
            return
        e = r["errors"]
        print(f"  {vals}: J={r['cost']:.3f} v={e['velocity']:.3f} Q={e['discharge']:+.3f} "
              f"({e['model_rate']:.1f}/tau) phi={e['phi']:.4f} stress={e['stress']:.3f} "
              f"[{r['wall_seconds']} s]", flush=True)


def step_value(key, value, step, direction):
    lo, hi, _, log = PARAMETERS[key]
    v = value * math.exp(direction * step) if log else value + direction * step
    return min(hi, max(lo, v))


def coordinate_search(ev, start, keys, budget, shrink_below):
    best = dict(start)
    best_r = ev.cost(best)
    steps = {k: PARAMETERS[k][2] for k in keys}
    while ev.runs < budget:
        improved = False
        for k in keys:
            for direction in (+1, -1):
                if ev.runs >= budget:
                    break
                trial = dict(best)
                trial[k] = step_value(k, best[k], steps[k], direction)
                if abs(trial[k] - best[k]) < 1e-12:
                    continue
                r = ev.cost(trial)
                if r["cost"] < best_r["cost"]:
                    best, best_r, improved = trial, r, True
                    # Keep going the same way while it pays.
                    while ev.runs < budget:
                        nxt = dict(best)
                        nxt[k] = step_value(k, best[k], steps[k], direction)
                        if abs(nxt[k] - best[k]) < 1e-12:
                            break
                        r2 = ev.cost(nxt)
                        if r2["cost"] >= best_r["cost"]:
                            break
                        best, best_r = nxt, r2
                    break
        if not improved:
            for k in keys:
                steps[k] *= 0.5
            if all(steps[k] < shrink_below * PARAMETERS[k][2] for k in keys):
                break
    return best, best_r


def current_defaults(scene):
    """The scene's values of the fitted keys: the defaults listed in
    docs/scene.md, overridden by what the scene file pins."""
    values = {}
    doc = os.path.join(ROOT, "docs", "scene.md")
    with open(doc) as f:
        for line in f:
            cols = [c.strip() for c in line.split("|")]
            if len(cols) > 3 and cols[1].strip("`") in PARAMETERS:
                values[cols[1].strip("`")] = float(cols[3].strip("`"))
    # a value pinned in the scene file wins
    section = None
    with open(scene) as f:
        for line in f:
            s = line.split("#")[0].strip()
            if s.startswith("["):
                section = s.strip("[]").strip()
            elif "=" in s and section:
                k, v = (x.strip() for x in s.split("=", 1))
                if f"{section}.{k}" in PARAMETERS:
                    values[f"{section}.{k}"] = float(v)
    return values


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--granflow", default=os.path.join(ROOT, "build", "bin", "granflow"))
    p.add_argument("--scene", default=os.path.join(ROOT, "config", "silo_w40.toml"))
    p.add_argument("--dem", default=os.path.join(ROOT, "config", "reference", "dem", "fields_W40_D6.txt"))
    p.add_argument("--discharge", default=os.path.join(ROOT, "config", "reference", "dem", "discharge_W40_D6.txt"))
    p.add_argument("--duration", type=float, default=20.0, help="sim time per run, tau (default 20)")
    p.add_argument("--from", dest="from_t", type=float, default=5.0,
                   help="time average over the DEM windows starting at or after this, tau (default 5)")
    p.add_argument("--workdir", default="/tmp/granflow-calibrate", help="sessions and the run cache")
    p.add_argument("--budget", type=int, default=40, help="largest number of new runs (default 40)")
    p.add_argument("--only", default="", help="comma-separated subset of the fitted keys")
    p.add_argument("--start", action="append", default=[], help="KEY=VALUE start value (repeatable)")
    p.add_argument("--set", action="append", default=[], help="extra fixed override passed to every run")
    p.add_argument("--evaluate", action="store_true", help="only evaluate the start point")
    a = p.parse_args()

    start = current_defaults(a.scene)
    for s in a.start:
        k, v = s.split("=", 1)
        if k not in PARAMETERS:
            sys.exit(f"--start: {k} is not a fitted key ({', '.join(PARAMETERS)})")
        start[k] = float(v)
    missing = [k for k in PARAMETERS if k not in start]
    if missing:
        sys.exit(f"no start value for {', '.join(missing)} (docs/scene.md not found?)")
    keys = [k for k in (a.only.split(",") if a.only else [k for k in PARAMETERS if k not in NAMED_ONLY]) if k]
    for k in keys:
        if k not in PARAMETERS:
            sys.exit(f"--only: {k} is not a fitted key")

    ev = Evaluator(a)
    print(f"start: {' '.join(overrides_of(start))}", flush=True)
    if a.evaluate:
        ev.cost(start)
        return
    best, r = coordinate_search(ev, start, keys, a.budget, 0.3)
    print("\nbest:", " ".join(overrides_of(best)))
    Evaluator.report(r)
    with open(os.path.join(a.workdir, "best.json"), "w") as f:
        json.dump({"values": best, "result": r}, f, indent=1)


if __name__ == "__main__":
    main()
