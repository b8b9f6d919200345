#!/usr/bin/env python3
"""granview in a real browser (issue 7): headless Debian chromium, driven
over WebDriver by python3-selenium through chromedriver, against granview and
a live granflowd. Run it inside a private network namespace
(deploy/netns-launch; ctest does): every process here talks over loopback
only, and chromium is started with its background networking off, so
NETNS_STRICT=1 sees no packet leave.

Checks: the page draws heat maps that change between frames (canvas pixels
read with JS); clicking "Close orifice" closes it on DDS (granctl state) and
the page shows the acknowledgement; a command the daemon rejects shows its
reason; the page measures the frames it draws per second; with the silo
paused, the pixel at the centre of every cell of the phi, speed and pressure
maps has matplotlib's viridis colour of the value the daemon published for
that cell (or, after the page's push control raised the plate to 5 d, the
plate's grey in the cells the daemon published as the plate) (read over DDS by the test's own dds_frame_dump, the slice computed
here from the raw arrays); a --read-only granview has no controls and
answers a forged command with 403. Saves a screenshot to
ARTIFACTS/granview.png.

  deploy/netns-launch python3 tests/integration/granview_browser_test.py \
    --granview build/bin/granview --granflowd build/bin/granflowd --granctl build/bin/granctl \
    --frame-dump build/bin/dds_frame_dump \
    --scene config/tests/silo_small.toml --domain 194 --artifacts build/test-artifacts
Extra: --daemon-arg=... (repeatable) adds granflowd options; --measure S
samples the page's frame rate and granview's CPU for S seconds and prints them.
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

CHROMIUM_FLAGS = [
    "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
    "--disable-background-networking", "--disable-component-update", "--no-first-run",
    "--no-default-browser-check", "--disable-sync", "--disable-default-apps", "--disable-extensions",
    "--disable-domain-reliability", "--disable-client-side-phishing-detection", "--no-pings",
    "--disable-breakpad", "--metrics-recording-only", "--no-proxy-server",
    "--disable-features=MediaRouter,OptimizationHints,Translate,AutofillServerCommunication,"
    "CertificateTransparencyComponentUpdater,InterestFeedContentSuggestions",
    # No name is resolved but loopback's: nothing can even ask a DNS server.
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost, EXCLUDE 127.0.0.1",
    "--window-size=1500,1200",
]


def fail(message):
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)
    print(f"ok: {message}")


class Processes:
    """Background processes, stopped (SIGTERM, then SIGKILL) in reverse order."""

    def __init__(self, tmp):
        self.tmp = tmp
        self.started = []

    def start(self, name, argv):
        out = open(os.path.join(self.tmp, f"{name}.out"), "w+")
        err = open(os.path.join(self.tmp, f"{name}.err"), "w+")
        p = subprocess.Popen(argv, stdout=out, stderr=err, stdin=subprocess.DEVNULL)
        self.started.append((name, p, out, err))
        return p

    def text(self, name, stream="out"):
        with open(os.path.join(self.tmp, f"{name}.{stream}")) as f:
            return f.read()

    def stop_all(self):
        for name, p, out, err in reversed(self.started):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


def wait_for(what, predicate, timeout, interval=0.1):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    fail(f"timed out after {timeout} s waiting for {what}")


def start_granview(procs, name, args, extra):
    procs.start(name, [args.granview, "--domain", str(args.domain), "--units", "silo",
                       "--listen", "127.0.0.1:0"] + extra)
    m = wait_for(f"{name} to serve", lambda: re.search(r"serving http://127\.0\.0\.1:(\d+)/", procs.text(name)), 20)
    return int(m.group(1))


def granctl_state(args):
    r = subprocess.run([args.granctl, "--unit", "silo", "--domain", str(args.domain), "--timeout", "20",
                        "--json", "state"], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        fail(f"granctl state: exit {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def canvas_digest(driver, canvas_id):
    """A hash of the canvas's pixels (FNV-1a over RGBA), read in the page."""
    return driver.execute_script("""
        const c = document.getElementById(arguments[0]);
        if (!c) return null;
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let h = 2166136261;
        for (let i = 0; i < d.length; i += 1) { h ^= d[i]; h = Math.imul(h, 16777619) >>> 0; }
        return h;""", canvas_id)


def viridis_reference():
    """The colour map the page must draw: matplotlib's viridis (its 256-entry
    table, linear between entries), t in [0, 1] -> RGB 0..255."""
    from matplotlib import colormaps  # Debian's python3-matplotlib
    table = colormaps["viridis"].colors

    def colour(t):
        x = min(max(t, 0.0), 1.0) * (len(table) - 1)
        i = min(int(x), len(table) - 2)
        f = x - i
        return [255 * (table[i][c] + f * (table[i + 1][c] - table[i][c])) for c in range(3)]
    return colour


EMPTY_RGB = [40, 40, 48]     # the page's colour for an empty cell (NaN)
SOLID_RGB = [150, 150, 150]  # the page's colour for a cell of the pushed plate
EMPTY_PHI = 0.05             # y-mean phi below which speed and pressure are not drawn (docs/granview.md)
SOLID_CELL = 0.5             # y-mean solid fraction from which a cell is drawn as the plate (docs/granview.md)
SOLID = "solid"              # a cell of the plate in published_slices
# The plate under x = 20..30 d of silo_small (cells 8..11), up to 5 d (rows 0, 1):
PLATE_ARGS = ["--set", "push.x_min=20", "--set", "push.x_max=30", "--set", "push.z_max=5"]
PLATE_CELLS = 4 * 2
COLOUR_TOLERANCE = 4      # of 255 per channel: the page's 33-stop table is within 2 of the full map


def published_slices(frame):
    """phi, speed and pressure on the x-z plane (y-averaged, [k][i], None =
    empty, SOLID = the plate in every map) from a FieldFrame as published
    (dds_frame_dump's JSON): the test's own reading of docs/granview.md, not
    the server's code."""
    nx, ny, nz = frame["nx"], frame["ny"], frame["nz"]
    phi, vel, sig, solid = frame["phi"], frame["velocity"], frame["stress"], frame["solid"]
    out = {"phi": [], "speed": [], "pressure": []}
    for k in range(nz):
        rows = {key: [] for key in out}
        for i in range(nx):
            cells = [(k * ny + j) * nx + i for j in range(ny)]
            p = sum(phi[c] for c in cells) / ny
            speed = sum((vel[3 * c] ** 2 + vel[3 * c + 1] ** 2 + vel[3 * c + 2] ** 2) ** 0.5 for c in cells) / ny
            pressure = sum(-(sig[6 * c] + sig[6 * c + 1] + sig[6 * c + 2]) / 3 for c in cells) / ny
            if sum(solid[c] for c in cells) / ny >= SOLID_CELL:
                for key in rows:
                    rows[key].append(SOLID)
                continue
            rows["phi"].append(p)
            rows["speed"].append(None if p < EMPTY_PHI else speed)
            rows["pressure"].append(None if p < EMPTY_PHI else pressure)
        for key in out:
            out[key].append(rows[key])
    return out


def check_heat_map_colours(driver, dump_dir, expected_plate, unit="silo"):
    """Each heat map's pixel at the centre of every cell (but where the white
    free-surface line crosses it) has the colour viridis gives the value the
    daemon published for that cell (phi on 0..0.7, speed and pressure on
    0..the frame's largest), the empty-cell grey, or, in `expected_plate`
    cells the daemon published as the pushed plate (y-mean solid >= 0.5), the
    plate's grey. The daemon is paused, so the page's last frame and the
    dump's converge on the same step."""
    def shown():
        return driver.execute_script(f"""
            const p = window.granview.units[{json.dumps(unit)}];
            if (!p || !p.frame) return null;
            return {{step: p.frame.step, maps: p.maps, surface: Array.from(floats(p.frame.surface))}};""")

    def settled():
        a = shown()
        if a is None or not os.path.exists(os.path.join(dump_dir, f"frame-{a['step']}.json")):
            return None
        time.sleep(1.0)  # longer than the bridge's poll and the page's frame interval
        b = shown()
        return b if b["step"] == a["step"] else None
    page = wait_for("the page and the DDS reader to show the same (last) frame", settled, 30, interval=0.2)
    step = page["step"]
    with open(os.path.join(dump_dir, f"frame-{step}.json")) as f:
        frame = json.load(f)
    slices = published_slices(frame)
    viridis = viridis_reference()
    nx, nz = frame["nx"], frame["nz"]
    summary = []
    for key in ("phi", "speed", "pressure"):
        geometry = page["maps"][key]
        check(geometry["step"] == step and geometry["nx"] == nx and geometry["nz"] == nz,
              f"the {key} map was drawn from step {step}, {nx} x {nz} cells")
        values = slices[key]
        if key == "phi":
            low, high = 0.0, 0.7
        else:
            finite = [v for row in values for v in row if v is not None and v != SOLID]
            low, high = 0.0, (max(finite) if finite and max(finite) > 0 else 1e-6)
        x0, y0, scale = geometry["x0"], geometry["y0"], geometry["scale"]
        points, expected = [], []
        for k in range(nz):
            for i in range(nx):
                px = int(x0 + (i + 0.5) * scale)
                py = int(y0 + (nz - 1 - k + 0.5) * scale)
                z = page["surface"][i]
                if z is not None and z == z:  # NaN: no line in this column
                    line_y = y0 + nz * scale - (z - frame["origin"][2]) / frame["h"] * scale
                    if abs(line_y - (py + 0.5)) < 9:  # the 1.5 px line and its miter joins
                        continue
                v = values[k][i]
                points.append([px, py, i, k, v])
                expected.append(EMPTY_RGB if v is None else SOLID_RGB if v == SOLID else viridis((v - low) / (high - low)))
        pixels = driver.execute_script("""
            const c = document.getElementById(arguments[0]);
            const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
            return arguments[1].map(([x, y]) => Array.from(d.slice((y * c.width + x) * 4, (y * c.width + x) * 4 + 4)));""",
            f"{unit}-{key}", points)
        worst, bad = 0.0, []
        for (px, py, i, k, v), want, got in zip(points, expected, pixels):
            diff = max(abs(got[c] - want[c]) for c in range(3))
            worst = max(worst, diff)
            if diff > COLOUR_TOLERANCE or got[3] != 255:
                bad.append(f"cell ({i}, {k}) value {v}: drawn {got[:3]}, expected {[round(c) for c in want]}")
        empty = sum(1 for p in points if p[4] is None)
        plate = sum(1 for p in points if p[4] == SOLID)
        spread = len({tuple(round(c) for c in e) for e in expected})
        summary.append(f"{key}: {len(points)} cells ({empty} empty, {plate} plate, {spread} distinct colours), "
                       f"worst {worst:.1f}/255")
        check(plate == expected_plate, f"{key}: {expected_plate} cells of the plate sampled ({plate})")
        check(len(points) >= nx * nz // 2 and spread >= 5,
              f"{key}: most cells sampled ({len(points)} of {nx * nz}) and the values spread ({spread} colours)")
        check(not bad, f"{key} map: every sampled cell within {COLOUR_TOLERANCE}/255 of viridis"
                       + ("" if not bad else f"; {len(bad)} off, e.g. " + "; ".join(bad[:4])))
    def largest(key):
        return max(v for r in slices[key] for v in r if v is not None and v != SOLID)
    print(f"heat map colours at step {step} (range speed 0..{largest('speed'):.4g}, "
          f"pressure 0..{largest('pressure'):.4g}): " + "; ".join(summary))


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def post_command(port, body, content_type="application/json"):
    req = urllib.request.Request(f"http://127.0.0.1:{port}/api/units/silo/command", data=body.encode(),
                                 headers={"Content-Type": content_type}, method="POST")
    try:
        with urllib.request.urlopen(req, timeout=20) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    for key in ("granview", "granflowd", "granctl", "frame_dump", "scene", "artifacts"):
        ap.add_argument(f"--{key.replace('_', '-')}", dest=key, required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--daemon-arg", action="append", default=[])
    ap.add_argument("--measure", type=float, default=0, help="seconds of frame-rate and CPU measurement")
    ap.add_argument("--max-fps", type=float, default=5)
    args = ap.parse_args()
    os.makedirs(args.artifacts, exist_ok=True)
    for tool in ("chromium", "chromedriver"):
        if not shutil.which(tool):
            fail(f"{tool} is not installed (deploy/install-deps.sh installs chromium and chromium-driver)")

    tmp = tempfile.mkdtemp(prefix="granview_browser_")
    procs = Processes(tmp)
    driver = None
    try:
        daemon_args = args.daemon_arg or ["--set", "discrete.enabled=true", "--set", "container.depth=3.5",
                                          "--set", "discrete.recycle=true"] + PLATE_ARGS
        env_cache = os.environ.setdefault("GRANFLOW_CACHE", os.path.join(tmp, "cache"))
        daemon = procs.start("granflowd", [args.granflowd, "--scene", args.scene, "--unit", "silo", "--domain",
                                           str(args.domain), "--pace", "max", "--status-hz", "4"] + daemon_args)
        dump_dir = os.path.join(tmp, "frames")
        procs.start("dds_frame_dump", [args.frame_dump, str(args.domain), "silo", dump_dir])
        port = start_granview(procs, "granview", args, ["--max-fps", str(args.max_fps)])
        print(f"granview on port {port}, granflowd pid {daemon.pid}, cache {env_cache}")

        options = webdriver.ChromeOptions()
        options.binary_location = shutil.which("chromium")
        for flag in CHROMIUM_FLAGS + [f"--user-data-dir={os.path.join(tmp, 'chromium-profile')}"]:
            options.add_argument(flag)
        service = Service(executable_path=shutil.which("chromedriver"),
                          service_args=["--allowed-ips=127.0.0.1", "--log-level=WARNING"],
                          log_path=os.path.join(tmp, "chromedriver.log"))
        driver = webdriver.Chrome(service=service, options=options)
        driver.set_script_timeout(30)
        driver.get(f"http://127.0.0.1:{port}/")

        # Heat maps drawn, and changing from frame to frame.
        wait_for("the first frame drawn (the daemon relaxes its scene first)",
                 lambda: driver.execute_script("return window.granview.framesDrawn") >= 1, 90)
        first = {f: canvas_digest(driver, f"silo-{f}") for f in ("phi", "speed", "pressure")}
        drawn = driver.execute_script("return window.granview.framesDrawn")
        wait_for("three more frames", lambda: driver.execute_script("return window.granview.framesDrawn") >= drawn + 3, 30)
        later = {f: canvas_digest(driver, f"silo-{f}") for f in ("phi", "speed", "pressure")}
        changed = [f for f in first if first[f] != later[f]]
        print(f"canvas digests {first} -> {later}")
        check(all(v is not None for v in first.values()), "the page has phi, speed and pressure canvases")
        check(changed, f"the heat maps change between frames (changed: {changed})")
        check(driver.find_element(By.ID, "silo-state-orifice").text.startswith("open"),
              "the page shows BoundaryState: orifice open")
        health = driver.find_element(By.ID, "silo-health").text
        check(health in ("ok", "lagging", "idle"), f"the page shows the Status health ({health!r})")

        # Close the orifice from the page: the ack on the page, the state on DDS.
        driver.find_element(By.ID, "silo-orifice-close").click()
        ack = wait_for("the acknowledgement", lambda: (lambda t: t if t.startswith(("accepted", "rejected", "no answer",
                                                                                     "refused")) else None)(
            driver.find_element(By.ID, "silo-ack").text), 30)
        print(f"page ack: {ack}")
        check(ack.startswith("accepted: orifice close"), "the page shows the accepted close")
        state = granctl_state(args)
        check(state["orifice_open"] is False, "granctl state: the orifice is closed on DDS")
        check(state["last_accepted_source"].startswith("granview@"), "the command came from granview")
        wait_for("the page's state to say closed",
                 lambda: driver.find_element(By.ID, "silo-state-orifice").text.startswith("closed"), 10)
        print("ok: the page's BoundaryState says closed")

        # A command the daemon rejects: the page shows the reason.
        width = driver.find_element(By.ID, "silo-width")
        width.clear()
        width.send_keys("1000")
        driver.find_element(By.ID, "silo-orifice-open").click()
        ack = wait_for("the rejection", lambda: (lambda t: t if t.startswith("rejected") else None)(
            driver.find_element(By.ID, "silo-ack").text), 30)
        print(f"page ack: {ack}")
        check("does not fit" in ack, "the page shows the daemon's rejection reason")

        # Open again (so the silo flows for the screenshot and the frame rate).
        width.clear()
        width.send_keys("0")
        driver.find_element(By.ID, "silo-orifice-open").click()
        wait_for("the reopening", lambda: driver.find_element(By.ID, "silo-ack").text.startswith("accepted: orifice open"), 30)
        time.sleep(3)
        fps = driver.execute_script("return window.granview.fps")
        print(f"page frame rate: {fps:.2f} frames drawn per second (--max-fps {args.max_fps})")
        check(fps > 0.5, "the page keeps drawing frames")
        shot = os.path.join(args.artifacts, "granview.png")
        driver.save_screenshot(shot)
        check(os.path.getsize(shot) > 10000, f"screenshot saved: {shot}")

        # The plate up to its top (5 d) from the page's push control, so two rows
        # of cells are the plate in the frames the colours are checked on.
        plate = not args.daemon_arg
        if plate:
            speed = driver.find_element(By.ID, "silo-push-speed")
            speed.clear()
            speed.send_keys("1")
            driver.find_element(By.ID, "silo-push").click()
            wait_for("the push", lambda: driver.find_element(By.ID, "silo-ack").text.startswith("accepted: push"), 30)
            end = time.monotonic() + 90
            while driver.find_element(By.ID, "silo-state-plate").text != "height 5 d":
                if time.monotonic() > end:
                    fail("the plate did not reach its top; the page shows: "
                         + driver.find_element(By.ID, "silo-state-plate").text + "; ack: "
                         + driver.find_element(By.ID, "silo-ack").text + "; " + json.dumps(granctl_state(args)))
                time.sleep(0.2)
            print("ok: the page's BoundaryState shows the plate at 5 d")

        # The colours: paused, the page's last frame is the last one published; its
        # pixels against the values the test read from DDS.
        driver.find_element(By.ID, "silo-pause").click()
        wait_for("the pause", lambda: driver.find_element(By.ID, "silo-ack").text.startswith("accepted: pause"), 30)
        check_heat_map_colours(driver, dump_dir, PLATE_CELLS if plate else 0)
        driver.find_element(By.ID, "silo-resume").click()
        wait_for("the resume", lambda: driver.find_element(By.ID, "silo-ack").text.startswith("accepted: resume"), 30)

        if args.measure > 0:
            gv = procs.started[1][1]
            c0, t0, d0 = cpu_seconds(gv.pid), time.monotonic(), driver.execute_script("return window.granview.framesDrawn")
            time.sleep(args.measure)
            c1, t1, d1 = cpu_seconds(gv.pid), time.monotonic(), driver.execute_script("return window.granview.framesDrawn")
            print(f"MEASURE over {t1 - t0:.1f} s: page drew {d1 - d0} frames = {(d1 - d0) / (t1 - t0):.2f} frames/s; "
                  f"page fps (last 5 s) {driver.execute_script('return window.granview.fps'):.2f}; "
                  f"granview CPU {c1 - c0:.2f} s = {(c1 - c0) / (t1 - t0):.3f} cores")

        # --read-only: no controls on the page, a forged command refused.
        ro_port = start_granview(procs, "granview_ro", args, ["--read-only"])
        driver.get(f"http://127.0.0.1:{ro_port}/")
        wait_for("the read-only page's first frame",
                 lambda: driver.execute_script("return window.granview.framesDrawn") >= 1, 30)
        check(driver.find_elements(By.ID, "silo-controls") == [] and driver.find_elements(By.TAG_NAME, "button") == [],
              "the read-only page has no controls")
        status, body = post_command(ro_port, '{"kind": "orifice_close"}')
        check(status == 403, f"a forged command to the read-only granview gets 403 ({body.strip()})")
        forged = driver.execute_async_script("""
            const done = arguments[arguments.length - 1];
            fetch('/api/units/silo/command', {method: 'POST', headers: {'Content-Type': 'application/json'},
                  body: JSON.stringify({kind: 'pause'})}).then(r => done(r.status), e => done(String(e)));""")
        check(forged == 403, f"a command forged from the page's own script gets 403 ({forged})")
        check(granctl_state(args)["paused"] is False, "the daemon was not paused")
        print("PASS")
    finally:
        if driver is not None:
            driver.quit()
        procs.stop_all()
        for name, p, _, _ in procs.started:
            if p.returncode not in (0, None, -signal.SIGTERM):
                print(f"{name} exited {p.returncode}; stderr:\n{procs.text(name, 'err')[-3000:]}", file=sys.stderr)
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
