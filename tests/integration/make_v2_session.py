#!/usr/bin/env python3
"""make_v2_session.py V1 V2: a session file of layout version 2 (the
granflowd recording of SESSION_V2 / docs/session.md) made from a `granflow
run` file V1 of at least 12 frames, with known values for the tests of
granreplay (tests/integration/granreplay_test.cc):

- root attrs format_version 2, unit "recorded", bead_diameter 0.001 m,
  writer "granflowd" (fixed-length strings, as a SWMR writer stores them);
- /frames/wall_time: frame k at 0.1 k s for k < 6, then 0.5 + 0.05 (k - 5) s
  (not proportional to sim time, so a replay timed by sim time shows);
- /status: rows at 0, 0.25, 0.5, 0.75 s: particles 700 + k, discharged 50 + k,
  real_time_factor 0.9 + 0.01 k, health "ok" but the last "lagging" with
  message "slow disk";
- /state: rows at 0 s (orifice open, width 2) and 0.55 s (width 3.25, last
  accepted granctl@test:1 seq 7);
- /commands: push 0.05 accepted, orifice open width 3.25 accepted, push 5
  rejected ("push speed 5 outside [-1, 1]").
"""
import shutil
import sys

import h5py
import numpy as np


def main(v1, v2):
    shutil.copyfile(v1, v2)
    with h5py.File(v2, "r+") as f:
        n = f["frames/time"].shape[0]
        if n < 12:
            sys.exit(f"{v1}: {n} frames, need 12")
        f.attrs["format_version"] = np.int32(2)
        f.attrs["unit"] = np.bytes_("recorded")
        f.attrs["bead_diameter"] = 0.001
        f.attrs["writer"] = np.bytes_("granflowd")
        wall = [0.1 * k if k < 6 else 0.5 + 0.05 * (k - 5) for k in range(n)]
        f["frames"].create_dataset("wall_time", data=np.array(wall, dtype="<f8"), maxshape=(None,), chunks=(1024,))

        status_t = np.dtype([
            ("wall_time", "<f8"), ("sim_time", "<f8"), ("real_time_factor", "<f8"),
            ("tau_per_wall_second", "<f8"), ("requested_pace", "<f8"), ("continuum_steps", "<u8"),
            ("discrete_steps", "<u8"), ("particles", "<u8"), ("discharged", "<u8"), ("discharge_rate", "<f8"),
            ("field_frames", "<u8"), ("field_frames_skipped", "<u8"), ("health", "S16"), ("health_message", "S128")])
        rows = []
        for k in range(4):
            lagging = k == 3
            rows.append((0.25 * k, 0.25 * k * 0.4, 0.9 + 0.01 * k, 9.0, 1.0, 100 * k, 10 * k, 700 + k, 50 + k, 4.0,
                         3 * k, 0, b"lagging" if lagging else b"ok", b"slow disk" if lagging else b""))
        f.create_dataset("status", data=np.array(rows, dtype=status_t), maxshape=(None,), chunks=(256,))

        state_t = np.dtype([
            ("wall_time", "<f8"), ("sim_time", "<f8"), ("orifice_open", "u1"), ("orifice_width", "<f8"),
            ("push_speed", "<f8"), ("plate_height", "<f8"), ("has_plate", "u1"), ("paused", "u1"),
            ("last_accepted_source", "S64"), ("last_accepted_seq", "<u8"), ("last_rejected_source", "S64"),
            ("last_rejected_seq", "<u8"), ("last_rejected_reason", "S128")])
        states = [(0.0, 0.0, 1, 2.0, 0.0, 0.0, 0, 0, b"", 0, b"", 0, b""),
                  (0.55, 0.6, 1, 3.25, 0.05, 0.0, 0, 0, b"granctl@test:1", 7, b"granctl@test:1", 8,
                   b"push speed 5 outside [-1, 1]")]
        f.create_dataset("state", data=np.array(states, dtype=state_t), maxshape=(None,), chunks=(256,))

        command_t = np.dtype([
            ("wall_time", "<f8"), ("sim_time", "<f8"), ("source", "S64"), ("seq", "<u8"), ("kind", "<i4"),
            ("push_speed", "<f8"), ("orifice_width", "<f8"), ("accepted", "u1"), ("reason", "S128")])
        # kind: granflow::CommandKind (ORIFICE_OPEN 0, ORIFICE_CLOSE 1, SET_PUSH_SPEED 2, ...)
        commands = [(0.2, 0.2, b"granctl@test:1", 6, 2, 0.05, 0.0, 1, b""),
                    (0.5, 0.5, b"granctl@test:1", 7, 0, 0.0, 3.25, 1, b""),
                    (0.6, 0.6, b"granctl@test:1", 8, 2, 5.0, 0.0, 0, b"push speed 5 outside [-1, 1]")]
        f.create_dataset("commands", data=np.array(commands, dtype=command_t), maxshape=(None,), chunks=(256,))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: make_v2_session.py V1 V2")
    main(sys.argv[1], sys.argv[2])
