#!/usr/bin/env bash
# Installs every Debian package granflow's build, tests and benchmarks need.
# Idempotent: safe to run again; packages already present are left as they are.
# Usage: sudo deploy/install-deps.sh      (or as root)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev
  libhdf5-dev hdf5-tools
  libspdlog-dev libfmt-dev
  libtomlplusplus-dev libcli11-dev
  libgtest-dev googletest libbenchmark-dev
  libcairo2-dev fonts-dejavu-core
  python3
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless
  iproute2 util-linux
  paraview python3-paraview python3-h5py   # tests: ParaView's XDMF readers load the session sidecar (~130 MB download, ~700 MB installed)
  libcpp-httplib-dev nlohmann-json3-dev   # granview (HTTP server, command JSON)
  libsystemd-dev prometheus-cpp-dev   # granflowd: sd_notify (Type=notify, watchdog), --metrics
  libssl-dev openssl   # DDS-Security: the participants check their [dds.security] files; deploy/pki/make-pki.sh
  tcpdump   # tests only: the security test captures loopback traffic (nothing readable when secured)
  systemd prometheus   # tests only: systemd-analyze verify of the unit file; a real Prometheus scrapes --metrics
  chromium chromium-driver python3-selenium   # tests only: granview's browser test (~77 s to install)
  python3-matplotlib lammps   # benchmarks: tests/bench/sweep_runtime_error.py (plot; --lammps); the browser test's reference viridis
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
