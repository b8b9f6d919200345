# Loads a session's XDMF sidecar in ParaView's real XDMF readers and checks what
# they give against the session's HDF5 datasets read with h5py.
#   pvpython xdmf_reader_check.py SESSION.xdmf SESSION.h5
# Readers: "XDMF Reader" (vtkXdmfReader, Xdmf 2 library), "Xdmf3 Reader S" and
# "Xdmf3 Reader T" (vtkXdmf3Reader, spatial / top-level partitioning). Per reader: the time steps (frame times and particle snapshot
# times), the grid's node dimensions, spacing and origin, at frame 1 and the last
# frame the cell values phi, velocity, speed, stress (a symmetric 3x3 or Tensor6
# xx xy xz yy yz zz), pressure and surface at a few cells (cell 0, the last, the
# fastest, the most compressed, 4 random ones), and per particle snapshot the count, the ids and
# positions of a few rows and that no point is NaN. Prints one line per check
# group; exits 1 at the first mismatch.
import sys

import h5py
import numpy as np
from paraview import simple
from vtkmodules.numpy_interface import dataset_adapter as dsa

xdmf, h5 = sys.argv[1], sys.argv[2]
f = h5py.File(h5, "r")
grid = f["grid"].attrs
nx, ny, nz, h, hy = int(grid["nx"]), int(grid["ny"]), int(grid["nz"]), float(grid["h"]), float(grid["hy"])
time = f["frames/time"][:]
phi, vel, stress, surface = (f["frames/" + n] for n in ("phi", "velocity", "stress", "surface"))
particles = "particles" in f
if particles:
    p = f["particles/all"]
    snap_time = p["position/time"][:]
    ids_all = p["id/value"][:]
    counts = [int((ids_all[s] >= 0).sum()) for s in range(len(snap_time))]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def close(a, b, what, rtol=1e-6, atol=1e-6):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.shape != b.shape or not np.allclose(a, b, rtol=rtol, atol=atol):
        fail(f"{what}: reader {a.tolist()} != session {b.tolist()}")


def blocks(reader, t):
    reader.UpdatePipeline(time=t)
    out = reader.GetClientSideObject().GetOutputDataObject(0)
    found = []
    if out.IsA("vtkCompositeDataSet"):
        it = out.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            found.append(it.GetCurrentDataObject())
            it.GoToNextItem()
    else:
        found.append(out)
    image = [b for b in found if b.IsA("vtkImageData")]
    points = [b for b in found if b.IsA("vtkUnstructuredGrid")]
    return (image[0] if image else None), (points[0] if points else None)


readers = {
    "XDMF Reader": lambda: simple.XDMFReader(FileNames=[xdmf]),
    "Xdmf3 Reader S": lambda: simple.Xdmf3ReaderS(FileName=[xdmf]),
    "Xdmf3 Reader T": lambda: simple.Xdmf3ReaderT(FileName=[xdmf]),
}
for name, make in readers.items():
    r = make()
    steps = np.array(sorted(r.TimestepValues))
    want = set(time.tolist()) | (set(snap_time[np.array(counts) > 0].tolist()) if particles else set())
    close(steps, sorted(want), f"{name}: time steps")
    print(f"{name}: {len(steps)} time steps = {len(time)} frame times"
          f"{' + snapshot times' if particles else ''}, {steps[0]:g} .. {steps[-1]:g} tau")

    for k in sorted({1, len(time) - 1}):
        img, _ = blocks(r, time[k])
        if img is None:
            fail(f"{name}: no grid at t = {time[k]}")
        if tuple(img.GetDimensions()) != (nx + 1, ny + 1, nz + 1):
            fail(f"{name}: node dims {img.GetDimensions()} != {(nx + 1, ny + 1, nz + 1)}")
        close(img.GetSpacing(), (h, hy, h), f"{name}: spacing")
        close(img.GetOrigin(), tuple(grid["origin"]), f"{name}: origin")
        cd = dsa.WrapDataObject(img).CellData
        v = vel[k].reshape(-1, 3).astype(np.float64)
        s = stress[k].reshape(-1, 6).astype(np.float64)
        pressure = -(s[:, 0] + s[:, 1] + s[:, 2]) / 3
        cells = sorted({0, nx * ny * nz - 1, int(np.argmax((v ** 2).sum(1))), int(np.argmax(pressure))} |
                       set(np.random.default_rng(k).choice(nx * ny * nz, 4, replace=False).tolist()))
        for c in cells:
            i, j, kk = c % nx, (c // nx) % ny, c // (nx * ny)
            close(np.asarray(cd["phi"])[c], phi[k, kk, j, i], f"{name}: phi frame {k} cell {c}")
            close(np.asarray(cd["surface"])[c], surface[k, kk, j, i], f"{name}: surface frame {k} cell {c}")
            close(np.asarray(cd["velocity"])[c], vel[k, kk, j, i], f"{name}: velocity frame {k} cell {c}")
            close(np.asarray(cd["speed"])[c], np.linalg.norm(v[c]), f"{name}: speed frame {k} cell {c}", rtol=1e-5)
            close(np.asarray(cd["pressure"])[c], pressure[c], f"{name}: pressure frame {k} cell {c}", rtol=1e-5,
                  atol=1e-5)
            xx, yy, zz, yz, xz, xy = s[c]
            got = np.asarray(cd["stress"])[c].reshape(-1)
            if got.size == 9:  # the XDMF Reader expands Tensor6 to the symmetric 3x3
                close(got, [xx, xy, xz, xy, yy, yz, xz, yz, zz], f"{name}: stress 3x3 frame {k} cell {c}")
            else:
                close(got, [xx, xy, xz, yy, yz, zz], f"{name}: stress Tensor6 frame {k} cell {c}")
        print(f"{name}: frame {k} (t = {time[k]:g}): dims {img.GetDimensions()}, spacing {img.GetSpacing()}, "
              f"cells {cells}: phi, surface, velocity, speed (max {np.linalg.norm(v, axis=1).max():.4g}), "
              f"pressure (max {pressure.max():.4g}), stress match")

    if particles:
        for sidx, ts in enumerate(snap_time):
            n = counts[sidx]
            if n == 0:
                continue
            _, pts = blocks(r, ts)
            if pts is None:
                fail(f"{name}: no particles at t = {ts}")
            if pts.GetNumberOfPoints() != n:
                fail(f"{name}: snapshot {sidx}: {pts.GetNumberOfPoints()} points, session has {n} particles")
            w = dsa.WrapDataObject(pts)
            xyz = np.asarray(w.Points)
            if not np.isfinite(xyz).all():
                fail(f"{name}: snapshot {sidx}: NaN positions")
            rows = sorted({0, n // 2, n - 1})
            close(xyz[rows], p["position/value"][sidx, rows], f"{name}: snapshot {sidx} positions")
            close(np.asarray(w.PointData["id"])[rows], ids_all[sidx, rows], f"{name}: snapshot {sidx} ids")
            close(np.asarray(w.PointData["diameter"])[rows], p["diameter/value"][sidx, rows],
                  f"{name}: snapshot {sidx} diameters")
            print(f"{name}: snapshot {sidx} (t = {ts:g}): {n} particles of {ids_all.shape[1]} rows, "
                  f"rows {rows} match, no NaN")
    simple.Delete(r)
print("OK")
