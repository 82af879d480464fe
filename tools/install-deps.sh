#!/usr/bin/env bash
# Installs the Debian 12 packages crushlab needs, only those missing. Idempotent; uses apt-get as root
# (or through sudo). Nothing is downloaded from anywhere but the Debian archive.
set -euo pipefail

packages=(
  g++ cmake ninja-build
  libomp-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libboost-math-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib python3-scipy python3-vtk9
  python3-dev pybind11-dev python3-pytest
)
for option in "$@"; do
  case "$option" in
    # The fuzzers need clang and its libFuzzer runtime (./dev fuzz).
    --fuzz) packages+=(clang libclang-rt-14-dev) ;;
    # The one-node Slurm of the slow tier's `--executor slurm` test (tools/slurm-local.sh; ./dev slow).
    # Installing them starts no daemon: the test starts its own and stops them.
    --slurm) packages+=(slurm-wlm munge) ;;
    *) echo "install-deps.sh: unknown option $option (allowed: --fuzz, --slurm)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "crushlab: installing Debian packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "crushlab: these packages are missing and this user cannot install them: ${missing[*]}" >&2
  echo "          run as root: apt-get install -y ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
# The package lists may be stale or absent on a fresh machine: refresh once, then install.
"${SUDO[@]}" apt-get update -qq
"${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
