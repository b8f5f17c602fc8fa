#!/usr/bin/env bash
# Installs exactly the Debian 12 packages idv needs, only when missing (with --tests, also what
# only the tests use).
# Idempotent: runs `apt-get update` only when something must be installed,
# and prints what it installs.
set -euo pipefail

PACKAGES=(
  # toolchain
  cmake ninja-build ccache g++ clang clang-format clang-tidy pkg-config
  # LLVM's linker (the build links with it where the compiler accepts -fuse-ld=lld)
  lld
  # libFuzzer and the sanitizer runtimes for clang (scripts/fuzz.sh)
  libclang-rt-14-dev
  # Qt 6 (Charts' CMake config needs the OpenGL and xkbcommon dev packages)
  qt6-base-dev qt6-charts-dev libqt6opengl6-dev libxkbcommon-dev libgl-dev
  # VTK rendering (benchmarks against vtkFixedPointVolumeRayCastMapper; Mesa under xvfb)
  libglew-dev libx11-dev libgl1-mesa-dri
  # imaging toolkits
  libvtk9-dev libinsighttoolkit5-dev libgdcm-tools libdcmtk-dev
  # test, benchmark, threading, json
  libgtest-dev libgmock-dev libbenchmark-dev libtbb-dev nlohmann-json3-dev libcli11-dev
  # headless display for VTK render windows and Qt tests
  xvfb xauth
  # DICOM validators used by the tests
  dcmtk dicom3tools
  # packaging: cpack's dependency list (dpkg-shlibdeps) and the desktop entry's validator
  dpkg-dev desktop-file-utils
)
# Only for the tests (`install-deps.sh --tests`, as scripts/test.sh calls it): the PACS the
# network tests start on 127.0.0.1 (Orthanc, seeded with curl through its REST API; openssl
# makes its TLS certificates), strace for the test that no program opens a socket unless told
# to, and the screening workflow the tests run on two cores (deploy/snakemake).
if [ "${1:-}" = "--tests" ]; then
  PACKAGES+=(orthanc curl strace openssl snakemake)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
# Debian starts an installed Orthanc as a system service (ports 4242 and 8042). The tests start
# their own on free ports; a service idv's set-up installed is stopped and disabled again.
for p in "${missing[@]}"; do
  if [ "$p" = orthanc ] && command -v systemctl > /dev/null && [ -d /run/systemd/system ]; then
    echo "install-deps: stopping and disabling the orthanc service the package started"
    $SUDO systemctl disable --now orthanc || true
  fi
done
