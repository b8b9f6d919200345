#!/usr/bin/python3
"""Write the LAMMPS data file (atom_style sphere) of the settled DEM pile
packing_W40.txt (x y z diameter, zero velocities, density 6/pi so m = d^3),
read by scripts/dem/in.repack to rebuild pour.restart without re-running the
33.5 tau pour (docs/calibration.md). Usage: make_packing_data.py PACKING OUT"""
import sys

rows = [l.split() for l in open(sys.argv[1]) if l.strip() and not l.startswith("#")]
with open(sys.argv[2], "w") as f:
    f.write("settled packing from packing_W40.txt (zero velocities)\n\n%d atoms\n1 atom types\n\n"
            "0 40 xlo xhi\n0 8 ylo yhi\n-10 90 zlo zhi\n\nAtoms # sphere\n\n" % len(rows))
    for i, (x, y, z, d) in enumerate(rows):
        f.write("%d 1 %s 1.909859317102744 %s %s %s\n" % (i + 1, d, x, y, z))
