#!/usr/bin/env bash
# The README's commands: `cmake/dev.sh run`, `cmake/dev.sh test` and `cmake/dev.sh package`.
# Installs the missing Debian 12 packages (non-interactive), configures and builds the release
# preset incrementally, then runs the daemon on its embedded default, runs the whole test suite,
# or builds the Debian package (build/release/package/gravitas_<version>_<arch>.deb).
set -euo pipefail

cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsqlite3-dev sqlite3 libsystemd-dev systemd
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  gnuplot-nox openssl
  clang-16 libclang-rt-16-dev
  libmujoco-dev
  dpkg-dev file help2man lintian bash-completion man-db
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "dev.sh: installing missing Debian packages: ${missing[*]}" >&2
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    "${missing[@]}"
fi

preset=release
if [ ! -f "build/${preset}/CMakeCache.txt" ]; then
  cmake --preset "${preset}"
fi
cmake --build --preset "${preset}"

case "${1:-}" in
  run)
    shift
    # A developer's run keeps its history under the build directory (the service uses its
    # StateDirectory); set GRAVITAS_DB or pass --db to put it elsewhere.
    export GRAVITAS_DB="${GRAVITAS_DB:-${PWD}/build/${preset}/history.db}"
    exec "build/${preset}/bin/gravitasd" "$@"
    ;;
  test)
    shift
    exec ctest --preset "${preset}" "$@"
    ;;
  package)
    cpack --preset "${preset}"
    ls -1 "build/${preset}"/package/gravitas_*.deb
    ;;
  *)
    echo "usage: cmake/dev.sh run|test|package [args...]" >&2
    exit 2
    ;;
esac
