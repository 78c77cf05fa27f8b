#!/usr/bin/env bash
# Installs every Debian package the build, the tests and the main job need, and the npm
# packages the tests use (pinned by tests/npm/package-lock.json). Idempotent: a second run
# installs nothing new.
#   --robot  only what the build needs, for a lab's real-time robot PC (run_lab.sh robot
#            --install): no Slurm or munge, no browser, no npm packages.
set -euo pipefail
profile=all
case "${1:-}" in
  "") ;;
  --robot) profile=robot ;;
  *) echo "install_deps: unknown option '$1' (--robot)" >&2; exit 2 ;;
esac

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config git
  cyclonedds-dev cyclonedds-tools libcycloneddsidl0
  libmujoco-dev libqhull-dev
  libtorch-dev
  libopencv-dev
  libspdlog-dev libfmt-dev
  catch2
  libosmesa6-dev
  libeigen3-dev
  libyaml-cpp-dev
  libcli11-dev
  nlohmann-json3-dev
  libcurl4-openssl-dev
  libcpp-httplib-dev
  libzstd-dev zstd
  gnuplot-nox ffmpeg jq
  iproute2 procps
  openssl
  slurm-wlm munge
  clang-format
  chromium
)

# Tests, the cluster and the rehearsal only: never on a robot PC.
NOT_ON_ROBOT=(slurm-wlm munge chromium clang-format)
if [ "$profile" = robot ]; then
  kept=()
  for p in "${PACKAGES[@]}"; do [[ " ${NOT_ON_ROBOT[*]} " == *" $p "* ]] || kept+=("$p"); done
  PACKAGES=("${kept[@]}")
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "install_deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install_deps: all Debian packages present"
fi

[ "$profile" = robot ] && exit 0

# Node.js: the machine image ships one (with npm); install Debian's only where none is present.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
fi

# npm packages for the MCAP interoperability test and the robot page's browser test (a CDP
# client that downloads no browser: the test drives Debian's chromium), pinned by the lockfile.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ -f "$here/tests/npm/package-lock.json" ] && { [ ! -d "$here/tests/npm/node_modules/@mcap/core" ] ||
  [ ! -d "$here/tests/npm/node_modules/puppeteer-core" ]; }; then
  echo "install_deps: npm ci in tests/npm"
  (cd "$here/tests/npm" && npm ci --no-audit --no-fund --loglevel=error)
fi
