#!/usr/bin/python3
"""Run time against error on the DEM reference silo (issue 4).

Runs `granflow run` on a scene (default config/silo_w40.toml, the 6 d DEM
reference) over a sweep of numerical parameters, compares every run with the
DEM reference (`granflow compare --json`) and writes:
  - a CSV: the parameters, wall and CPU seconds, tau per wall second, every
    error of compare --json (velocity material/flowing, phi, stress and its
    components, discharge rate);
  - a PNG: run time (CPU seconds of the single-threaded run, or wall seconds
    with --time wall) against the velocity error (flowing cells) with the
    Pareto front marked (python3-matplotlib);
  - a Markdown table of the Pareto front (CSV name + _pareto.md).
With --lammps it also runs LAMMPS (tests/bench/lammps/) and the model on the
same scene for the same short sim time and prints the wall seconds per tau of
both and their ratio (also written as CSV name + _lammps.json).

The sweep is built around the scene's defaults, read at run time from
`granflow scene SCENE` (never hard-coded): grid spacing h = 2 h0, h0, h0 / 2;
the CFL factor from half the default up to the predicted stability limit
(sqrt(1 + z^2) - z, z = numerics.elastic_damping); the discrete interval
(adaptive max_displacement x0.5, x2; fixed intervals of continuum steps; a
fixed interval in tau via max_interval with the adaptive trigger off); the
elastic moduli K and G scaled together (x0.25, x4). One parameter moves at a
time from the default; a few runs combine h with the cheaper settings.
tests/bench/README.md says how to run it and what it costs.

Usage (from the repository root, after building):
  /usr/bin/python3 tests/bench/sweep_runtime_error.py --csv docs/bench/sweep.csv
  /usr/bin/python3 tests/bench/sweep_runtime_error.py --list
  /usr/bin/python3 tests/bench/sweep_runtime_error.py --only 'h=5,cfl=0.25' --csv /tmp/part.csv
  /usr/bin/python3 tests/bench/sweep_runtime_error.py --lammps-only --csv docs/bench/sweep.csv
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LAMMPS_DIR = os.path.join(ROOT, "tests", "bench", "lammps")

METRICS = ["velocity_material", "velocity_flowing", "phi", "stress", "stress_xx", "stress_zz", "stress_xz"]
PARAMS = ["h", "cfl", "discrete_mode", "max_displacement", "max_strain_overlap", "fixed_interval", "max_interval", "stiffness_scale",
          "bulk_modulus", "shear_modulus", "hourglass"]
COLUMNS = (["name", "group"] + PARAMS +
           ["status", "sim_time", "dt", "dt_mean", "continuum_steps", "discrete_steps", "wall_seconds", "cpu_seconds",
            "run_wall_seconds", "tau_per_wall_second"] +
           METRICS + ["model_rate", "dem_rate", "discharge_error", "commit"])


def log(msg):
    print(msg, flush=True)


def fmt_g(v, digits=4):
    return "" if v is None else (f"{v:.{digits}g}" if isinstance(v, float) else str(v))


def run_timed(cmd, **kw):
    """Runs cmd; returns (exit code, wall seconds, stdout, stderr)."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    out, err = p.communicate()
    wall = time.monotonic() - t0
    return p.returncode, wall, out, err


class ChildCpu:
    """CPU seconds (user + system) of all reaped children so far: the difference of two now() calls
    around one run is that run's CPU time (runs are sequential)."""

    def __init__(self):
        import resource
        self.resource = resource

    def now(self):
        r = self.resource.getrusage(self.resource.RUSAGE_CHILDREN)
        return r.ru_utime + r.ru_stime


def effective_scene(granflow, scene, sets=()):
    cmd = [granflow, "scene", scene]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"granflow scene {scene} failed ({r.returncode}): {r.stderr.strip()}")
    return tomllib.loads(r.stdout)


def git_commit():
    r = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return (r.stdout.strip() or "unknown") + ("+dirty" if dirty else "")


def build_sweep(sc, dt_study=False):
    """The runs: (name, group, {key: value} overrides), from the scene's defaults sc. dt_study adds the
    time-step convergence runs: cfl down to 1/8 of the default with the hourglass damping as it is (a
    fraction per step) and off, and the damping scaled with the step (the same fraction per tau)."""
    h0 = sc["grid"]["h"]
    cfl0 = sc["numerics"]["cfl"]
    z = sc["numerics"]["elastic_damping"]
    cfl_limit = math.sqrt(1 + z * z) - z  # predicted stability limit of the damped scheme (docs/model.md)
    strain0 = sc["discrete"]["max_strain_overlap"]
    K0, G0 = sc["material"]["bulk_modulus"], sc["material"]["shear_modulus"]

    def r3(x):
        return float(f"{x:.3g}")

    runs = [("default", "default", {})]
    for h in (2 * h0, h0 / 2):
        runs.append((f"h={h:g}", "h", {"grid.h": h}))
    cfls = sorted({r3(0.25 * cfl0), r3(0.5 * cfl0), r3(0.75 * cfl0), r3(0.5 * (cfl0 + cfl_limit)),
                   r3(0.98 * cfl_limit)} - {cfl0})
    for c in cfls:
        runs.append((f"cfl={c:g}", "cfl", {"numerics.cfl": c}))
    for f in (0.5, 2.0):
        e = r3(min(1.0, f * strain0))
        runs.append((f"max_strain_overlap={e:g}", "discrete", {"discrete.max_strain_overlap": e}))
    for n in (2, 8, 32):
        runs.append((f"fixed_interval={n}", "discrete", {"discrete.fixed_interval": n}))
    # A fixed interval in tau: the adaptive triggers off (no strain trigger, the largest max_displacement)
    # and max_interval short.
    off = {"discrete.max_strain_overlap": 0, "discrete.max_displacement": 2.0}
    runs.append(("max_interval=0.2", "discrete", {**off, "discrete.max_interval": 0.2}))
    for s in (0.25, 4.0):
        runs.append((f"stiffness x{s:g}", "stiffness",
                     {"material.bulk_modulus": r3(s * K0), "material.shear_modulus": r3(s * G0), "_scale": s}))
    # Combinations: the coarse grid with the cheaper settings, the fine grid with the default ones.
    c_hi = r3(0.5 * (cfl0 + cfl_limit))
    runs.append((f"h={2 * h0:g} cfl={c_hi:g}", "combined", {"grid.h": 2 * h0, "numerics.cfl": c_hi}))
    runs.append((f"h={2 * h0:g} stiffness x0.25", "combined",
                 {"grid.h": 2 * h0, "material.bulk_modulus": r3(0.25 * K0),
                  "material.shear_modulus": r3(0.25 * G0), "_scale": 0.25}))
    runs.append((f"h={2 * h0:g} max_strain_overlap={r3(2 * strain0):g}", "combined",
                 {"grid.h": 2 * h0, "discrete.max_strain_overlap": r3(min(1.0, 2 * strain0))}))
    runs.append((f"h={h0:g} stiffness x0.25 cfl={c_hi:g}", "combined",
                 {"numerics.cfl": c_hi, "material.bulk_modulus": r3(0.25 * K0),
                  "material.shear_modulus": r3(0.25 * G0), "_scale": 0.25}))
    c_lo = r3(0.5 * cfl0)
    runs.append((f"h={2 * h0:g} cfl={c_lo:g}", "combined", {"grid.h": 2 * h0, "numerics.cfl": c_lo}))
    runs.append((f"h={h0 / 2:g} cfl={c_lo:g}", "combined", {"grid.h": h0 / 2, "numerics.cfl": c_lo}))
    runs.append((f"h={h0 / 2:g} cfl={c_hi:g}", "combined", {"grid.h": h0 / 2, "numerics.cfl": c_hi}))
    runs.append((f"h={h0 / 2:g} stiffness x0.25", "combined",
                 {"grid.h": h0 / 2, "material.bulk_modulus": r3(0.25 * K0),
                  "material.shear_modulus": r3(0.25 * G0), "_scale": 0.25}))
    runs.append((f"h={h0 / 2:g} max_strain_overlap={r3(0.5 * strain0):g}", "combined",
                 {"grid.h": h0 / 2, "discrete.max_strain_overlap": r3(0.5 * strain0)}))
    # The cheap accurate corner: a small time step (cfl or stiffness) with a long discrete interval.
    runs.append((f"cfl={c_lo:g} max_interval=0.2", "combined",
                 {"numerics.cfl": c_lo, **off, "discrete.max_interval": 0.2}))
    runs.append(("stiffness x4 max_interval=0.2", "combined",
                 {"material.bulk_modulus": r3(4 * K0), "material.shear_modulus": r3(4 * G0), "_scale": 4.0,
                  **off, "discrete.max_interval": 0.2}))
    runs.append((f"stiffness x4 cfl={c_lo:g}", "combined",
                 {"material.bulk_modulus": r3(4 * K0), "material.shear_modulus": r3(4 * G0), "_scale": 4.0,
                  "numerics.cfl": c_lo}))
    if dt_study:
        hg0 = sc["numerics"]["hourglass"]
        runs.append((f"cfl={r3(cfl0 / 8):g}", "dt study", {"numerics.cfl": r3(cfl0 / 8)}))
        for f in (1, 2, 4, 8):
            runs.append((f"hourglass=0 cfl={r3(cfl0 / f):g}", "dt study",
                         {"numerics.hourglass": 0, "numerics.cfl": r3(cfl0 / f)}))
        runs.append((f"hourglass={r3(hg0 / 2):g} cfl={r3(cfl0 / 2):g}", "dt study",
                     {"numerics.hourglass": r3(hg0 / 2), "numerics.cfl": r3(cfl0 / 2)}))
    return runs, cfl_limit


def params_of(sc, overrides, K0):
    """The parameter columns of one run, from its effective scene."""
    d = sc["discrete"]
    fixed = d["fixed_interval"]
    return {
        "h": sc["grid"]["h"], "cfl": sc["numerics"]["cfl"],
        "discrete_mode": "fixed" if fixed > 0 else
        ("max_interval" if d["max_displacement"] >= 2.0 and d["max_strain_overlap"] == 0 else "adaptive"),
        "max_displacement": d["max_displacement"], "max_strain_overlap": d["max_strain_overlap"],
        "fixed_interval": fixed, "max_interval": d["max_interval"],
        "stiffness_scale": overrides.get("_scale", round(sc["material"]["bulk_modulus"] / K0, 6)),
        "bulk_modulus": sc["material"]["bulk_modulus"], "shear_modulus": sc["material"]["shear_modulus"],
        "hourglass": sc["numerics"]["hourglass"],
    }


def set_args(overrides):
    out = []
    for k, v in overrides.items():
        if not k.startswith("_"):
            out += ["--set", f"{k}={v}"]
    return out


def run_one(args, name, group, overrides, K0, commit, cpu, work):
    sets = set_args(overrides)
    sc = effective_scene(args.granflow, args.scene, sets[1::2])
    row = {"name": name, "group": group, "commit": commit, "sim_time": None}
    row.update(params_of(sc, overrides, K0))
    tag = "".join(ch if ch.isalnum() or ch in ".=" else "_" for ch in name)
    h5, summary, cmp_json = (os.path.join(work, f"{tag}{ext}") for ext in (".h5", ".summary.json", ".compare.json"))
    cmd = (["nice", "-n", str(args.nice), args.granflow, "run", args.scene, "--duration", str(args.duration),
            "--frame-every", "0.1", "--out", h5, "--summary-json", summary, "-q"] + sets)
    c0 = cpu.now()
    code, wall, _, err = run_timed(cmd)
    row["cpu_seconds"] = cpu.now() - c0
    row["wall_seconds"] = wall
    s = {}
    if os.path.exists(summary):
        with open(summary) as f:
            s = json.load(f)
    row.update(status=s.get("status", f"exit {code}") if code == 0 else f"exit {code}: {err.strip()[-200:]}",
               sim_time=s.get("sim_time"), dt=s.get("dt"), continuum_steps=s.get("continuum_steps"),
               discrete_steps=s.get("discrete_steps"), run_wall_seconds=s.get("wall_seconds"))
    if code == 0 and row["sim_time"]:
        row["tau_per_wall_second"] = row["sim_time"] / wall
        add_derived(row)
        cmd = [args.granflow, "compare", h5, "--dem", args.dem, "--discharge", args.discharge,
               "--until", str(args.duration), "--json", cmp_json]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            row["status"] = f"compare exit {r.returncode}: {r.stderr.strip()[-200:]}"
        else:
            with open(cmp_json) as f:
                c = json.load(f)
            for m in METRICS:
                row[m] = c["overall"]["metrics"][m]["value"]
            if c["discharge"]:
                row.update(model_rate=c["discharge"]["model_rate"], dem_rate=c["discharge"]["dem_rate"],
                           discharge_error=c["discharge"]["relative_error"])
    if not args.keep:
        for p in (h5, summary, cmp_json):
            if os.path.exists(p):
                os.remove(p)
    return row


def add_derived(row):
    """dt_mean: sim time / continuum steps (the final dt varies with the jet's speed)."""
    if row.get("dt_mean") is None and row.get("sim_time") and row.get("continuum_steps"):
        row["dt_mean"] = row["sim_time"] / row["continuum_steps"]


def pareto_front(rows, xkey, ykey):
    """Rows not dominated in (xkey, ykey), both minimised; sorted by xkey."""
    ok = [r for r in rows if r.get("status") == "ok" and r.get(xkey) is not None and r.get(ykey) is not None]
    ok.sort(key=lambda r: (r[xkey], r[ykey]))
    front, best = [], math.inf
    for r in ok:
        if r[ykey] < best:
            front.append(r)
            best = r[ykey]
    return front


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: fmt_g(r.get(k), 6) for k in COLUMNS})


def read_csv(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            for k, v in r.items():
                if k in ("name", "group", "status", "commit", "discrete_mode"):
                    continue
                r[k] = float(v) if v not in ("", None) else None
            rows.append(r)
    return rows


def pareto_markdown(front, xkey):
    lines = ["| run | h (d) | cfl | mean dt (tau) | discrete interval | K, G scale | CPU s | wall s | tau / wall s | v_flow | v_mat | "
             "phi | stress | discharge |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in front:
        mode = r["discrete_mode"]
        interval = (f"fixed {int(r['fixed_interval'])} steps" if mode == "fixed" else
                    f"every {r['max_interval']:g} tau" if mode == "max_interval" else
                    f"adaptive {r['max_strain_overlap']:g} d overlap" if r.get("max_strain_overlap") else
                    f"adaptive {r['max_displacement']:g} d")
        de = r.get("discharge_error")
        lines.append(f"| {r['name']} | {r['h']:g} | {r['cfl']:g} | {r['dt_mean']:.4f} | {interval} | x{r['stiffness_scale']:g} | "
                     f"{r['cpu_seconds']:.1f} | {r['wall_seconds']:.1f} | {r['tau_per_wall_second']:.2f} | {r['velocity_flowing']:.3f} | "
                     f"{r['velocity_material']:.3f} | {r['phi']:.4f} | {r['stress']:.3f} | "
                     f"{'' if de is None else f'{de:+.3f}'} |")
    return "\n".join(lines) + "\n"


def plot(path, rows, front, xkey, ykey, title):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("no matplotlib (apt install python3-matplotlib, run with /usr/bin/python3): no PNG")
        return False
    ok = [r for r in rows if r.get("status") == "ok" and r.get(ykey) is not None]
    fig, ax = plt.subplots(figsize=(11, 6.5))
    markers = {}
    for r in ok:
        markers.setdefault(r["h"], "osD^v"[len(markers) % 5])
    colours = {"default": "black", "h": "tab:purple", "cfl": "tab:blue", "discrete": "tab:green",
               "stiffness": "tab:orange", "combined": "tab:red", "dt study": "tab:brown"}
    seen = set()
    for r in ok:
        key = (r["group"], r["h"])
        ax.scatter(r[xkey], r[ykey], marker=markers[r["h"]], color=colours.get(r["group"], "grey"), s=40,
                   label=f"{r['group']}, h = {r['h']:g} d" if key not in seen else None, zorder=3)
        seen.add(key)
        ax.annotate(r["name"], (r[xkey], r[ykey]), fontsize=6, xytext=(4, 3), textcoords="offset points")
    fx, fy = [r[xkey] for r in front], [r[ykey] for r in front]
    ax.step(fx, fy, where="post", color="red", lw=1.2, zorder=2, label="Pareto front")
    ax.scatter(fx, fy, s=160, facecolors="none", edgecolors="red", lw=1.5, zorder=4)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall seconds per run" if xkey == "wall_seconds" else
                  "CPU seconds per run (single-threaded: the wall time on a free core)")
    ax.set_ylabel("velocity error, relative L2 over flowing cells (time-averaged)")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return True


# ---- LAMMPS side by side -----------------------------------------------------------------------

def write_lammps_data(packing, path, width, depth):
    """The packing (x y z diameter) as a LAMMPS atom_style sphere data file, density 6/pi (m = d^3)."""
    atoms = []
    with open(packing) as f:
        for line in f:
            s = line.split("#", 1)[0].split()
            if len(s) >= 4:
                atoms.append(tuple(float(v) for v in s[:4]))
    with open(path, "w") as f:
        f.write(f"granflow: {os.path.basename(packing)} as LAMMPS data (tests/bench/sweep_runtime_error.py)\n\n")
        f.write(f"{len(atoms)} atoms\n1 atom types\n\n")
        f.write(f"0 {width:g} xlo xhi\n0 {depth:g} ylo yhi\n-10 90 zlo zhi\n\nAtoms # sphere\n\n")
        for i, (x, y, z, d) in enumerate(atoms, 1):
            f.write(f"{i} 1 {d:.8g} 1.909859317102744 {x:.8g} {y:.8g} {z:.8g}\n")
    return len(atoms)


def lammps_version(lmp):
    for line in subprocess.run([lmp, "-h"], capture_output=True, text=True).stdout.splitlines():
        if "Simulator - " in line:
            return "LAMMPS " + line.split("Simulator - ", 1)[1].strip()
    return "unknown"


def lammps_compare(args, commit, cpu):
    """LAMMPS in.drain and the model on the same scene for args.lammps_tau: wall seconds per tau."""
    lmp = shutil.which(args.lmp)
    if not lmp:
        sys.exit(f"{args.lmp} not found (apt install lammps)")
    sc = effective_scene(args.granflow, args.scene)
    if sc["packing"]["source"] == "generate":
        sys.exit("--lammps needs a scene whose packing is a file (the DEM pile), not a generated one")
    packing = os.path.join(os.path.dirname(os.path.abspath(args.scene)), sc["packing"]["source"])
    width, depth = sc["container"]["width"], sc["container"]["depth"]
    D = sc["orifice"]["width"]
    if abs(sc["orifice"]["center"] - width / 2) > 1e-9:
        sys.exit("in.drain has the slot centred; the scene's orifice is not")
    T = args.lammps_tau
    work = tempfile.mkdtemp(prefix="granflow_lammps_", dir=args.work)
    n = write_lammps_data(packing, os.path.join(work, "pile.data"), width, depth)
    for f in ("in.drain", "in.restart_from_data"):
        shutil.copy(os.path.join(LAMMPS_DIR, f), work)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    log(f"LAMMPS: {n} particles from {packing}; restart file from the data file")
    code, wall, _, err = run_timed(["nice", "-n", str(args.nice), lmp, "-in", "in.restart_from_data",
                                    "-var", "data", "pile.data", "-log", "log.restart"], cwd=work, env=env)
    if code != 0:
        sys.exit(f"LAMMPS restart from the data file failed ({code}); see {work}/log.restart")
    log(f"LAMMPS: drain D = {D:g} d, W = {width:g} d for {T:g} tau (nice {args.nice}, one process) ...")
    c0 = cpu.now()
    code, lwall, _, err = run_timed(["nice", "-n", str(args.nice), lmp, "-in", "in.drain", "-var", "D", f"{D:g}",
                                     "-var", "W", f"{width:g}", "-var", "tdrain", f"{T:g}", "-var", "restart",
                                     "pile.restart", "-log", "log.drain"], cwd=work, env=env)
    lcpu = cpu.now() - c0
    if code != 0:
        sys.exit(f"LAMMPS drain failed ({code}); see {work}/log.drain")
    loop = None
    with open(os.path.join(work, "log.drain")) as f:
        for line in f:
            if line.startswith("Loop time of"):
                loop = float(line.split()[3])
            if line.startswith("DRAIN"):
                drain_line = line.strip()
    log(f"LAMMPS: {lwall:.1f} s wall ({lcpu:.1f} s CPU), loop time {loop:.1f} s; {drain_line}")

    log(f"model: granflow run {args.scene} for {T:g} tau (nice {args.nice}) ...")
    h5, summary = os.path.join(work, "model.h5"), os.path.join(work, "model.summary.json")
    c0 = cpu.now()
    code, mwall, _, err = run_timed(["nice", "-n", str(args.nice), args.granflow, "run", args.scene, "--duration",
                                     f"{T:g}", "--frame-every", "0.1", "--out", h5, "--summary-json", summary, "-q"])
    mcpu = cpu.now() - c0
    if code != 0:
        sys.exit(f"granflow run failed ({code}): {err.strip()}")
    with open(summary) as f:
        s = json.load(f)
    stepping = sum(s["phases"].values())
    res = {
        "scene": args.scene, "sim_time": T, "orifice_width": D, "particles": n, "commit": commit,
        "lammps_wall_seconds": lwall, "lammps_cpu_seconds": lcpu, "lammps_loop_seconds": loop,
        "lammps_wall_per_tau": lwall / T, "lammps_loop_per_tau": loop / T,
        "model_wall_seconds": mwall, "model_cpu_seconds": mcpu, "model_stepping_seconds": stepping,
        "model_wall_per_tau": mwall / T, "model_stepping_per_tau": stepping / T,
        "ratio_wall": lwall / mwall, "ratio_cpu": lcpu / mcpu, "ratio_loop_to_stepping": loop / stepping,
        "lammps_version": lammps_version(lmp),
    }
    log(f"per tau of sim time: LAMMPS {res['lammps_wall_per_tau']:.2f} s wall ({res['lammps_loop_per_tau']:.2f} s "
        f"in its time loop), model {res['model_wall_per_tau']:.3f} s wall ({res['model_stepping_per_tau']:.3f} s "
        f"stepping); ratio LAMMPS / model: {res['ratio_wall']:.1f} (wall), {res['ratio_cpu']:.1f} (CPU), "
        f"{res['ratio_loop_to_stepping']:.1f} (time loops only)")
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--granflow", default=os.path.join(ROOT, "build", "bin", "granflow"))
    ap.add_argument("--scene", default=os.path.join(ROOT, "config", "silo_w40.toml"))
    ap.add_argument("--dem", default=os.path.join(ROOT, "config", "reference", "dem", "fields_W40_D6.txt"))
    ap.add_argument("--discharge", default=os.path.join(ROOT, "config", "reference", "dem", "discharge_W40_D6.txt"))
    ap.add_argument("--duration", type=float, default=20.0, help="sim time per run, tau (default 20)")
    ap.add_argument("--csv", default="sweep_runtime_error.csv", help="CSV to write (the PNG and _pareto.md beside)")
    ap.add_argument("--png", help="PNG to write (default: the CSV's name with .png)")
    ap.add_argument("--only", help="comma-separated run names (or parts of names) to run, of those --list shows")
    ap.add_argument("--list", action="store_true", help="list the runs and exit")
    ap.add_argument("--dt-study", action="store_true",
                    help="add the time-step convergence runs (cfl to 1/8 of the default, hourglass damping off "
                         "or scaled with the step)")
    ap.add_argument("--append", action="store_true", help="add the rows to an existing --csv (e.g. with --only)")
    ap.add_argument("--replot", action="store_true", help="no runs: plot and tabulate an existing --csv")
    ap.add_argument("--time", choices=["cpu", "wall"], default="cpu",
                    help="run time of the front and the plot: CPU seconds of the (single-threaded) run, what it "
                         "takes on a free core (default), or wall seconds (depends on the machine's load)")
    ap.add_argument("--lammps", action="store_true", help="also run LAMMPS and the model side by side")
    ap.add_argument("--lammps-only", action="store_true", help="only the LAMMPS side by side, no sweep")
    ap.add_argument("--lammps-tau", type=float, default=2.0, help="sim time of the side by side, tau (default 2)")
    ap.add_argument("--lmp", default="lmp", help="the LAMMPS executable (default lmp)")
    ap.add_argument("--nice", type=int, default=10, help="nice level of the runs (default 10)")
    ap.add_argument("--work", default=None, help="directory for the session files (default: a temp dir)")
    ap.add_argument("--keep", action="store_true", help="keep the session files")
    args = ap.parse_args()

    if not args.replot and not os.access(args.granflow, os.X_OK):
        sys.exit(f"{args.granflow}: not found; build first (cmake --build build)")
    os.makedirs(os.path.dirname(os.path.abspath(args.csv)), exist_ok=True)
    base = os.path.splitext(args.csv)[0]
    png = args.png or base + ".png"
    xkey = "wall_seconds" if args.time == "wall" else "cpu_seconds"
    commit = git_commit()
    cpu = ChildCpu()

    if args.lammps or args.lammps_only:
        res = lammps_compare(args, commit, cpu)
        with open(base + "_lammps.json", "w") as f:
            json.dump(res, f, indent=2)
        log(f"wrote {base}_lammps.json")
        if args.lammps_only:
            return

    if args.replot:
        rows = read_csv(args.csv)
        for r in rows:
            add_derived(r)
        write_csv(args.csv, rows)  # the same rows, with columns added since they were measured
    else:
        sc = effective_scene(args.granflow, args.scene)
        runs, cfl_limit = build_sweep(sc, args.dt_study)
        if args.only:  # comma-separated: a name runs that entry, other text every entry containing it
            wanted = [w.strip() for w in args.only.split(",") if w.strip()]
            names = {r[0] for r in runs}
            runs = [r for r in runs if any(r[0] == w if w in names else w in r[0] for w in wanted)]
        log(f"scene {args.scene} at commit {commit}: defaults h {sc['grid']['h']:g} d, cfl {sc['numerics']['cfl']:g} "
            f"(predicted limit {cfl_limit:.3f}), K {sc['material']['bulk_modulus']:g}, "
            f"G {sc['material']['shear_modulus']:g}, discrete max_strain_overlap "
            f"{sc['discrete']['max_strain_overlap']:g} d, max_displacement "
            f"{sc['discrete']['max_displacement']:g} d, fixed_interval {sc['discrete']['fixed_interval']}; "
            f"{len(runs)} runs of {args.duration:g} tau")
        if args.list:
            for name, group, ov in runs:
                log(f"  {name:40s} {group:10s} {' '.join(set_args(ov)[1::2])}")
            return
        work = args.work or tempfile.mkdtemp(prefix="granflow_sweep_")
        os.makedirs(work, exist_ok=True)
        K0 = sc["material"]["bulk_modulus"]
        rows, t_start = (read_csv(args.csv) if args.append and os.path.exists(args.csv) else []), time.monotonic()
        for i, (name, group, ov) in enumerate(runs, 1):
            log(f"[{i}/{len(runs)}] {name} ({' '.join(set_args(ov)[1::2]) or 'defaults'}) ...")
            row = run_one(args, name, group, ov, K0, commit, cpu, work)
            rows.append(row)
            elapsed = time.monotonic() - t_start
            if row["status"] == "ok":
                de = row.get("discharge_error")
                log(f"    {row['wall_seconds']:.1f} s wall, {row['cpu_seconds']:.1f} s CPU, "
                    f"{row['tau_per_wall_second']:.2f} tau/s, dt {row['dt']:.4g}, {row['discrete_steps']} discrete "
                    f"steps; v_flow {fmt_g(row.get('velocity_flowing'), 3)}, phi {fmt_g(row.get('phi'), 3)}, "
                    f"stress {fmt_g(row.get('stress'), 3)}, discharge {'' if de is None else f'{de:+.3f}'}; "
                    f"sweep {elapsed / 60:.1f} min so far")
            else:
                log(f"    FAILED: {row['status']}")
            write_csv(args.csv, rows)  # after every run: a partial sweep is kept
        if not args.work and not args.keep:
            shutil.rmtree(work, ignore_errors=True)
        log(f"wrote {args.csv} ({len(rows)} runs, {(time.monotonic() - t_start) / 60:.1f} min)")
        rows = read_csv(args.csv)

    front = pareto_front(rows, xkey, "velocity_flowing")
    md = pareto_markdown(front, xkey)
    with open(base + "_pareto.md", "w") as f:
        f.write(md)
    print("\nPareto front (run time against velocity error, flowing cells):\n" + md)
    commits = sorted({r["commit"] for r in rows})
    plotted = plot(png, rows, front, xkey, "velocity_flowing",
         f"{os.path.basename(args.scene)}, {args.duration:g} tau, against the 6 d DEM reference "
         f"(t >= 5 tau time-averaged); commit {', '.join(commits)}")
    log(f"wrote {png + ' and ' if plotted else ''}{base}_pareto.md")


if __name__ == "__main__":
    main()
