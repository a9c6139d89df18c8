#!/usr/bin/env bash
# Installs every Debian 12 package argus needs to build, test and run. Idempotent: packages
# already present are left alone, and apt-get runs only when something is missing.
# Usage (as root): deploy/setup.sh
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # DDS: Fast DDS 2.9, its CDR library, the IDL code generator and the `fastdds` tool
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # algorithms and images
  libeigen3-dev libopencv-dev
  # configuration (protobuf text format) and command line
  libprotobuf-dev protobuf-compiler libcli11-dev nlohmann-json3-dev
  # the YAML flow form of samples typed on the command line (argus topic pub)
  libyaml-cpp-dev
  # recordings: chunk compression
  libzstd-dev liblz4-dev zlib1g-dev
  # DDS Security keystores (deploy/security/make_keystore.sh, common/dds/security) and the
  # multi-host tests' network namespaces (ip netns, veth)
  openssl libssl-dev iproute2
  # tests and benchmarks; libfaketime steps the wall clock of a scenario in the clock-step test
  libgtest-dev libgmock-dev libbenchmark-dev libfaketime
  # the terminal the monitor's test looks at (argus monitor in tmux: send-keys, capture-pane)
  tmux
  # real test data: vtest.avi, tree.avi, rubberwhale1/2.png
  opencv-doc
  # the argus Python module (python/) and its tests: pybind11, the system Python's headers,
  # numpy, pytest; matplotlib for README's plot and Pillow for reading PNG exports in the tests
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-pil
)

# Node.js runs the official MCAP reader (@mcap/core) in the recording tests. The machine image
# may bring its own Node.js (with npm); Debian's packages are the fallback.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}" >&2
  echo "setup: run this script as root (or install them with sudo apt-get install)" >&2
  exit 1
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
