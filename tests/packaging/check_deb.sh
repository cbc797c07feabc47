#!/usr/bin/env bash
# Builds the Debian package from an already-built tree (cpack, into a scratch directory) and
# checks what an operator gets: the files, the conffile, the unit's paths and user, the maintainer
# scripts, the man pages, and lintian's verdict when lintian is installed.
# Usage: check_deb.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work="${build}/packaging-test"
rm -rf "${work}"
mkdir -p "${work}"

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
check() {  # check DESCRIPTION COMMAND...: a failing command is one failure, the test goes on
  local what=$1
  shift
  if ! "$@" >"${work}/check.out" 2>&1; then
    fail "${what}"
    sed 's/^/    /' "${work}/check.out" >&2
  fi
}

(cd "${build}" && cpack -G DEB -B "${work}" >"${work}/cpack.log" 2>&1) || {
  cat "${work}/cpack.log" >&2
  echo "FAIL: cpack could not build the package" >&2
  exit 1
}
debs=("${work}"/gravitas_*.deb)
[ -f "${debs[0]}" ] || { echo "FAIL: no gravitas_*.deb in ${work}" >&2; exit 1; }
deb=${debs[0]}
echo "package: ${deb##*/} ($(du -k "${deb}" | cut -f1) KiB)"

dpkg-deb -c "${deb}" | awk '{print $NF}' | sed 's#^\./#/#' >"${work}/files"
dpkg-deb -e "${deb}" "${work}/control"
dpkg-deb -x "${deb}" "${work}/root"
root="${work}/root"

# Files. The unit's directory follows the configured GRAVITAS_SYSTEMD_UNIT_DIR.
unit=$(grep -E '/systemd/system/gravitas\.service$' "${work}/files" || true)
[ -n "${unit}" ] || fail "no gravitas.service under a systemd/system directory"
for f in /usr/bin/gravitasd /usr/bin/gravitas /usr/bin/gravitas-harness \
         /usr/lib/sysusers.d/gravitas.conf /etc/gravitas/gravitasd.toml \
         /usr/share/man/man8/gravitasd.8.gz /usr/share/man/man1/gravitas.1.gz \
         /usr/share/man/man1/gravitas-harness.1.gz \
         /usr/share/bash-completion/completions/gravitas \
         /usr/share/bash-completion/completions/gravitasd \
         /usr/share/bash-completion/completions/gravitas-harness \
         /usr/share/doc/gravitas/copyright /usr/share/doc/gravitas/changelog.gz \
         /usr/include/gravitas/driver.h /usr/share/doc/gravitas/examples/realtime.conf \
         /usr/share/doc/gravitas/examples/two-link-description.toml; do
  grep -qx "${f}" "${work}/files" || fail "missing ${f}"
done
# The simulator as a driver plugin, under the multiarch library directory.
grep -qE '^/usr/lib/[^/]+/gravitas/libgravitas-simulator\.so$' "${work}/files" ||
  fail "missing the simulator plugin /usr/lib/<multiarch>/gravitas/libgravitas-simulator.so"
if ! command -v help2man >/dev/null; then
  fail "help2man is not installed, so the build wrote no man pages (Debian package help2man; cmake/dev.sh installs it, then reconfigure)"
fi
check "nothing but the package's paths (no build or source tree, no /usr/local)" \
  sh -c "! grep -vE '^/(usr/(bin|include/gravitas|lib/(systemd|sysusers\.d|[^/]+/gravitas)|share/(man|bash-completion|doc))|etc/gravitas|lib/systemd)(/|\$)|^/(usr|usr/lib|usr/lib/[^/]+|usr/include|usr/share|etc|lib)?/?\$' '${work}/files'"

# Control fields and the conffile.
check "Package: gravitas" grep -qx 'Package: gravitas' "${work}/control/control"
check "Depends on systemd (sysusers) and, through dpkg-shlibdeps, Fast DDS" \
  sh -c "grep '^Depends:' '${work}/control/control' | grep -q 'systemd' &&
         grep '^Depends:' '${work}/control/control' | grep -q 'libfastrtps'"
check "conffiles lists /etc/gravitas/gravitasd.toml" \
  grep -qx /etc/gravitas/gravitasd.toml "${work}/control/conffiles"
check "the conffile is the embedded default (gravitasd --print-default-config)" \
  sh -c "'${build}/bin/gravitasd' --print-default-config | cmp - '${root}/etc/gravitas/gravitasd.toml'"
check "the packaged gravitasd reads /etc/gravitas/gravitasd.toml without --config" \
  sh -c "'${root}/usr/bin/gravitasd' --help | grep -q /etc/gravitas/gravitasd.toml"

# The unit: the installed path of gravitasd, the static user, no build paths.
u="${root}${unit}"
check "ExecStart=/usr/bin/gravitasd" grep -q '^ExecStart=/usr/bin/gravitasd ' "${u}"
check "User=gravitas and Group=gravitas" sh -c "grep -qx User=gravitas '${u}' && grep -qx Group=gravitas '${u}'"
check "UMask=0027, StateDirectoryMode=0750" sh -c "grep -qx UMask=0027 '${u}' && grep -qx StateDirectoryMode=0750 '${u}'"
check "no DynamicUser=" sh -c "! grep -q '^DynamicUser=' '${u}'"
check "no build-tree path in the unit" sh -c "! grep -qF '${build}' '${u}'"
check "sysusers.d creates the user gravitas" grep -qE '^u gravitas - ' "${root}/usr/lib/sysusers.d/gravitas.conf"
if command -v systemd-analyze >/dev/null; then
  systemd-analyze security --offline=yes --no-pager "${u}" >"${work}/security" 2>&1 || true
  exposure=$(sed -n 's/.*Overall exposure level for gravitas\.service: \([0-9.]*\).*/\1/p' "${work}/security")
  echo "packaged unit's exposure: ${exposure:-?}"
  check "the packaged unit's exposure is at most 2.0" awk -v e="${exposure:-99}" 'BEGIN { exit !(e <= 2.0) }'
fi

# Maintainer scripts: present, executable, shell, set -e, the user created, the service not
# enabled or started by the package.
for s in postinst prerm postrm; do
  f="${work}/control/${s}"
  [ -x "${f}" ] || { fail "${s} missing or not executable"; continue; }
  check "${s} is sh and sets -e" sh -c "head -1 '${f}' | grep -qx '#!/bin/sh' && grep -qx 'set -e' '${f}'"
  check "${s} parses" sh -n "${f}"
  check "${s} neither enables nor starts the service" \
    sh -c "! grep -v '^ *#' '${f}' | grep -E '(systemctl|deb-systemd-(helper|invoke))[^#]* (enable|start)( |\$)'"
done
check "postinst runs systemd-sysusers gravitas.conf" grep -q 'systemd-sysusers .*gravitas\.conf' "${work}/control/postinst"
check "postinst reloads systemd" grep -q 'daemon-reload' "${work}/control/postinst"
check "prerm stops the service on remove" grep -q 'deb-systemd-invoke stop gravitas.service' "${work}/control/prerm"

# Man pages: each names its program and renders without warnings.
for page in man8/gravitasd.8 man1/gravitas.1 man1/gravitas-harness.1; do
  f="${root}/usr/share/man/${page}.gz"
  name=$(basename "${page%.*}")
  check "${page} is the page of ${name}" sh -c "zcat '${f}' | grep -qi '^\.TH \"*${name}'"
  if command -v man >/dev/null; then
    check "${page} renders without warnings" \
      sh -c "out=\$(LC_ALL=C.UTF-8 MANROFFSEQ='' MANWIDTH=80 man --warnings -E UTF-8 -l '${f}' 2>&1 >/dev/null); [ -z \"\$out\" ] || { echo \"\$out\"; false; }"
  fi
done

# The group can read the history: the packaged gravitasd writes it as a service user would under
# the unit's UMask into a directory of StateDirectoryMode; a member of the group reads it with the
# packaged gravitas, anyone else is refused. Needs root (setpriv to other ids).
if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null; then
  umask_value=$(sed -n 's/^UMask=//p' "${u}")
  mode=$(sed -n 's/^StateDirectoryMode=//p' "${u}")
  state="${work}/state"
  mkdir -p "${state}"
  chmod 0755 "${work}"
  chown 64000:64000 "${state}"
  chmod "${mode}" "${state}"
  if setpriv --reuid=64000 --regid=64000 --clear-groups sh -c \
      "umask ${umask_value}; exec '${root}/usr/bin/gravitasd' --config '${root}/etc/gravitas/gravitasd.toml' --db '${state}/history.db' --runner synthetic --cycles 1 --interval 0 --domain 229" \
      >"${work}/daemon.log" 2>&1; then
    check "a member of the service's group reads the history" \
      setpriv --reuid=64001 --regid=64001 --groups=64000 "${root}/usr/bin/gravitas" history --db "${state}/history.db" --format csv
    check "someone outside the group cannot" \
      sh -c "! setpriv --reuid=64001 --regid=64001 --clear-groups '${root}/usr/bin/gravitas' history --db '${state}/history.db'"
    echo "history read by the group: $(ls -l "${state}" | awk 'NR > 1 {printf "%s %s; ", $1, $NF}')"
  else
    fail "the packaged gravitasd did not run one synthetic cycle on the packaged conffile"
    sed 's/^/    /' "${work}/daemon.log" >&2
  fi
else
  echo "not root: the group's read access to the history is not checked"
fi

if command -v lintian >/dev/null; then
  # --fail-on: errors and warnings fail the test; overrides (with their reasons) are shipped in
  # /usr/share/lintian/overrides/gravitas.
  if lintian --fail-on error,warning --tag-display-limit 0 "${deb}" >"${work}/lintian" 2>&1; then
    echo "lintian: clean (errors and warnings)"
    sed 's/^/    /' "${work}/lintian"
  else
    fail "lintian reports errors or warnings"
    sed 's/^/    /' "${work}/lintian" >&2
  fi
else
  echo "lintian is not installed (Debian package lintian): skipped"
fi

if [ "${failures}" -ne 0 ]; then
  echo "${failures} check(s) failed; the package is ${deb}" >&2
  exit 1
fi
echo "the package holds what it should"
