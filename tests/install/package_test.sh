#!/usr/bin/env bash
# The Debian packages installed for real, in a throwaway root: an overlay of / (its changes in
# a tmpfs) in private mount and network namespaces, entered with chroot, so neither this
# machine nor CI's is changed. Builds both packages (CPack), runs lintian (no errors), installs
# them with dpkg, then, as a user of the robot's computer would: the installed `anguilla
# --version`, `check` of the shipped square mission, `run` of it from an empty folder on the
# simulated eel (DDS on, loopback only), `man -w anguilla`, the bash completion, `systemd-
# analyze verify` of the unit (not enabled by the installation), the system user, the consumer
# program built against the installed anguilla-dev; then removal (the conffile stays) and purge
# (nothing left but what Debian policy keeps: the system user). Root only: otherwise skipped
# (exit 77), never passed.
# Usage: package_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
if [[ $(id -u) -ne 0 ]] || ! unshare --mount --net true 2>/dev/null; then
  echo "SKIP: needs root (mount namespace, overlay, chroot)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

echo "== cpack"
(cd "$build" && cpack -G DEB -B "$work/debs" >"$work/cpack.log" 2>&1) ||
  fail "cpack: $(tail -5 "$work/cpack.log")"
version=$(sed -n 's/^project(anguilla VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
arch=$(dpkg --print-architecture)
deb="$work/debs/anguilla_${version}_${arch}.deb"
dev="$work/debs/anguilla-dev_${version}_${arch}.deb"
[[ -f $deb && -f $dev ]] || fail "CPack did not write $deb and $dev: $(ls "$work/debs")"
echo "== lintian"
suppressed=$(grep -v '^#' "$src/scripts/packaging/lintian-suppressed" | paste -sd, -)
for p in "$deb" "$dev"; do
  lintian --fail-on error ${suppressed:+--suppress-tags "$suppressed"} "$p" >"$work/lintian.log" 2>&1 ||
    fail "lintian $(basename "$p"): $(grep -v 'root privileges' "$work/lintian.log")"
  grep -v 'root privileges' "$work/lintian.log" || true
done

echo "== install in a throwaway root"
# The steps inside the chroot; each prints "ok: ..." or fails the script with its reason.
cat >"$work/inside.sh" <<'INSIDE'
set -uo pipefail
fail() { echo "FAIL (inside): $*" >&2; exit 1; }
cd /tmp
dpkg -i /tmp/debs/anguilla_*.deb /tmp/debs/anguilla-dev_*.deb >/tmp/dpkg.log 2>&1 ||
  fail "dpkg -i: $(tail -20 /tmp/dpkg.log)"
echo "ok: dpkg -i"
v=$(/usr/bin/anguilla --version) || fail "anguilla --version"
[[ $v == "anguilla $VERSION" ]] || fail "anguilla --version printed '$v', expected 'anguilla $VERSION'"
echo "ok: $v"
mkdir -p /tmp/empty && cd /tmp/empty
anguilla check /usr/share/anguilla/missions/square.lua >/tmp/check.out 2>&1 ||
  fail "check square.lua: $(tail -5 /tmp/check.out)"
echo "ok: anguilla check /usr/share/anguilla/missions/square.lua"
anguilla run /usr/share/anguilla/missions/square.lua --sim --fast >/tmp/run.out 2>&1 ||
  fail "run square.lua: $(tail -5 /tmp/run.out)"
[[ -z $(ls -A /tmp/empty) ]] || fail "run left files in the folder it ran in: $(ls -A /tmp/empty)"
echo "ok: anguilla run /usr/share/anguilla/missions/square.lua --sim --fast (from an empty folder)"
# require from anywhere: the installed lib/ for a mission without one, the mission's own first.
mkdir -p /tmp/m1 /tmp/m2/lib
printf 'local g = require("geometry")\nassert(g.wrap, "the installed geometry")\nlog.info("installed lib")\n' >/tmp/m1/m.lua
printf 'return {mine = true}\n' >/tmp/m2/lib/geometry.lua
printf 'local g = require("geometry")\nassert(g.mine, "the own lib/ first")\nlog.info("own lib")\n' >/tmp/m2/m.lua
anguilla check /tmp/m1/m.lua >/tmp/m1.out 2>&1 || fail "require from the installed lib: $(tail -3 /tmp/m1.out)"
anguilla check /tmp/m2/m.lua >/tmp/m2.out 2>&1 || fail "require from the mission's own lib: $(tail -3 /tmp/m2.out)"
echo "ok: require: the installed lib/ for /tmp/m1/m.lua, the mission's own lib/ first for /tmp/m2/m.lua"
cd /tmp
man -w anguilla >/tmp/man.out 2>&1 || fail "man -w anguilla: $(cat /tmp/man.out)"
grep -q "/usr/share/man/man1/anguilla.1.gz" /tmp/man.out || fail "man -w: $(cat /tmp/man.out)"
zcat /usr/share/man/man1/anguilla.1.gz | grep -q '^.SS "anguilla teleop"' ||
  fail "the manual page has no section for teleop"
echo "ok: man -w anguilla: $(cat /tmp/man.out)"
words=$(bash -c 'source /usr/share/bash-completion/completions/anguilla
  COMP_WORDS=(anguilla ""); COMP_CWORD=1; _anguilla; echo "${COMPREPLY[*]}"
  COMP_WORDS=(anguilla run --no-); COMP_CWORD=2; _anguilla; echo "${COMPREPLY[*]}"')
grep -q "teleop" <<<"$words" && grep -q -- "--no-dds" <<<"$words" ||
  fail "bash completion gave: $words"
echo "ok: bash completion: $(tr '\n' '|' <<<"$words")"
cp /lib/systemd/system/anguilla-teleop@.service /tmp/anguilla-teleop@eel.service
systemd-analyze verify /lib/systemd/system/anguilla-teleop@.service >/tmp/verify.out 2>&1 ||
  fail "systemd-analyze verify: $(cat /tmp/verify.out)"
[[ ! -s /tmp/verify.out ]] || fail "systemd-analyze verify said: $(cat /tmp/verify.out)"
echo "ok: systemd-analyze verify anguilla-teleop@.service"
[[ -z $(find /etc/systemd/system -name 'anguilla-teleop@*' 2>/dev/null) ]] ||
  fail "the installation enabled the unit: $(find /etc/systemd/system -name 'anguilla-teleop@*')"
echo "ok: the unit is not enabled"
getent passwd anguilla >/dev/null || fail "no system user anguilla"
echo "ok: system user $(getent passwd anguilla)"
[[ -f /etc/anguilla/eel.yaml ]] || fail "no /etc/anguilla/eel.yaml"
grep -qx /etc/anguilla/eel.yaml /var/lib/dpkg/info/anguilla.conffiles || fail "eel.yaml is no conffile"
echo "ok: conffile /etc/anguilla/eel.yaml"
rm -rf /tmp/consumer
cmake -S /tmp/src/tests/install -B /tmp/consumer -G Ninja >/tmp/consumer.log 2>&1 &&
  cmake --build /tmp/consumer >>/tmp/consumer.log 2>&1 || fail "consumer build: $(tail -20 /tmp/consumer.log)"
grep -q "/usr/lib/.*cmake/Anguilla" /tmp/consumer/CMakeCache.txt || fail "the consumer did not find the installed package"
out=$(/tmp/consumer/forward_gait) || fail "consumer: $out"
echo "ok: consumer program on the installed anguilla-dev: $out"
# A service's cache and state, as the unit would leave them, must go on purge.
mkdir -p /var/cache/anguilla/gaits /var/lib/anguilla && touch /var/lib/anguilla/eel.safety.json
dpkg -r anguilla-dev anguilla >/tmp/remove.log 2>&1 || fail "dpkg -r: $(tail -5 /tmp/remove.log)"
[[ ! -e /usr/bin/anguilla ]] || fail "dpkg -r left /usr/bin/anguilla"
[[ -f /etc/anguilla/eel.yaml ]] || fail "dpkg -r removed the conffile (it stays until purge)"
echo "ok: dpkg -r (the conffile stays)"
dpkg -P anguilla >/tmp/purge.log 2>&1 || fail "dpkg -P: $(tail -5 /tmp/purge.log)"
for p in /etc/anguilla /var/cache/anguilla /var/lib/anguilla /usr/share/anguilla /usr/include/anguilla; do
  [[ ! -e $p ]] || fail "purge left $p"
done
getent passwd anguilla >/dev/null || fail "purge removed the system user (Debian keeps it)"
echo "ok: dpkg -P (nothing left but the system user)"
INSIDE

unshare --mount --net --propagation private bash -s -- "$work" "$src" "$version" <<'OUTSIDE'
set -uo pipefail
work=$1 src=$2 version=$3
root="$work/root"
mkdir -p "$root"
mount -t tmpfs -o size=2g tmpfs "$root" || exit 1
mkdir -p "$root/upper" "$root/overlay" "$root/merged"
mount -t overlay overlay -o "lowerdir=/,upperdir=$root/upper,workdir=$root/overlay" "$root/merged" || exit 1
m="$root/merged"
mount --bind /proc "$m/proc"
mount --bind /dev "$m/dev"
mount -t tmpfs -o size=64m tmpfs "$m/dev/shm"
mount -t tmpfs tmpfs "$m/tmp"
mount -t tmpfs tmpfs "$m/run"
mkdir -p "$m/tmp/debs" "$m/tmp/src"
cp "$work"/debs/*.deb "$m/tmp/debs/"
mount --bind "$src" "$m/tmp/src"
ip link set lo up
chroot "$m" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root VERSION="$version" \
  bash /dev/stdin <"$work/inside.sh"
rc=$?
# What the package left in the overlay's changes after the purge: only Debian's own records
# (dpkg's database and log, man-db's cache of formatted pages, which man-db itself expires).
left=$(cd "$root/upper" && find . -path '*anguilla*' ! -path './var/lib/dpkg/*' ! -path './var/log/*' \
  ! -path './var/cache/man/*' ! -path './tmp/*' 2>/dev/null)
if [[ $rc -eq 0 && -n $left ]]; then
  echo "FAIL: the purge left: $left" >&2
  rc=1
fi
exit $rc
OUTSIDE
rc=$?
[[ $rc -eq 0 ]] || fail "the installed package (see above)"
echo "package: built, lintian-clean, installed, used, removed and purged in a throwaway root"
