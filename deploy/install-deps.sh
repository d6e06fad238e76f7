#!/usr/bin/env bash
# Installs every Debian 12 package the simulator needs to build, test and plot. Idempotent: installs only
# what is missing, and does nothing (no apt-get update) when everything is already there.
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config git      # compiler and build
  libfastrtps-dev fastddsgen fastdds-tools   # Fast DDS 2.9: DDS middleware, IDL code generator, shm/discovery tools
  default-jre-headless                       # runs fastddsgen (a Java program)
  libeigen3-dev                              # vectors, matrices, quaternions
  libslicot-dev                              # SLICOT SB02OD: Riccati solver of the formation LQR (pulls LAPACK, BLAS)
  libsundials-dev                            # ARKODE explicit adaptive Runge-Kutta integrator
  libyaml-cpp-dev                            # scenario files
  libcli11-dev                               # command-line parsing of every executable
  nlohmann-json3-dev                         # summary.json and other machine-readable outputs
  libssl-dev                                 # SHA-256 for the state digest
  openssl                                    # DDS Security: the run's CA, certificates, signed permissions (--secure)
  iproute2 nftables                          # ip netns, tc netem / nft: multi-host tests in network namespaces
  libzstd-dev liblz4-dev zlib1g-dev          # MCAP recording: chunk compression (zstd, lz4) and CRC-32 (zlib)
  libgtest-dev googletest                    # unit and integration tests
  python3 python3-matplotlib python3-numpy   # plots of run results (Debian's /usr/bin/python3)
  procps                                     # pgrep/ps used by tests to check that no process is left
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Tests only: Node.js and npm read our recordings with the reference MCAP library @mcap/core. A machine may
# have them from elsewhere (e.g. a vendor build of Node that ships npm); Debian's are taken only if absent.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[[ $(id -u) == 0 ]] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
