#!/usr/bin/env bash
# Run a command in this checkout on FreeCAD 1.0 (Debian 13 "trixie"), inside a chroot on a Debian 12 host.
#   bash scripts/freecad1.sh                 # the whole suite: make test (setup.sh + pytest) inside
#   bash scripts/freecad1.sh CMD ARGS...     # any command, run from the copied checkout's root
# Idempotent. The first run builds the chroot (debootstrap --variant=minbase from the host's Debian
# mirror, then the packages in scripts/freecad1-packages.txt; ~10-15 min, ~2.5 GB) into
# $SUBDIV_FREECAD1_CACHE (default /var/cache/subdiv-freecad1); later runs only install packages added
# to the list since, copy the checkout in (git ls-files + untracked files git does not ignore: what CI
# sees) and run. /proc, /sys, /dev are bind-mounted for the run and unmounted on exit (trap), also when
# interrupted. A stamp file marks a finished debootstrap: a half-built root is removed and rebuilt.
# Runs as root (debootstrap, chroot, mount). trixie is never added to the host's apt sources.
set -euo pipefail

SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CACHE="${SUBDIV_FREECAD1_CACHE:-/var/cache/subdiv-freecad1}"
ROOTFS="$CACHE/root"
STAMP="$CACHE/debootstrap.done"
SUITE=trixie
PKGLIST="$SRC/scripts/freecad1-packages.txt"
WORK=/work/SubdivWorkbench      # where the checkout is copied inside the chroot

say() { echo "freecad1: $*" >&2; }
die() { say "$*"; exit 2; }

[ "$(id -u)" = 0 ] || die "must run as root (debootstrap, chroot and mount need it)"
mkdir -p "$CACHE"

# one run at a time: a second run's unmount would pull /proc etc. from under the first
exec 9>"$CACHE/lock"
if ! flock -n 9; then
    say "another run holds $CACHE/lock; waiting"
    flock 9
fi

mounted_under() { # mount points at or below $1, deepest first
    awk -v r="$1" '$2 == r || index($2, r "/") == 1 { print $2 }' /proc/self/mounts | sort -r
}
unmount_all() {
    local m
    for m in $(mounted_under "$ROOTFS"); do
        umount "$m" 2>/dev/null || umount -l "$m" || say "WARNING: could not unmount $m"
    done
}
# Long steps run as a process group of their own (setsid) that a signal to this script ends too:
# bash runs a trap only once its foreground child has finished, so the child runs in the
# background and is waited for.
CHILD=""
run() {
    setsid "$@" &
    CHILD=$!
    local rc=0
    wait "$CHILD" || rc=$?
    CHILD=""
    return "$rc"
}
stop_child() {
    if [ -n "$CHILD" ]; then
        kill -TERM -- "-$CHILD" 2>/dev/null || true
        for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 -- "-$CHILD" 2>/dev/null || break; sleep 1; done
        kill -KILL -- "-$CHILD" 2>/dev/null || true
        wait "$CHILD" 2>/dev/null || true
    fi
}
trap unmount_all EXIT
trap 'say "interrupted"; stop_child; exit 130' INT
trap 'say "terminated"; stop_child; exit 143' TERM

# ---- 1. the base system (debootstrap), rebuilt when a previous build did not finish -------------
mirror() { # the host's Debian mirror: first URIs of a deb822 source that lists a Debian suite
    local f uri
    for f in /etc/apt/sources.list.d/debian.sources /etc/apt/sources.list.d/*.sources; do
        [ -f "$f" ] || continue
        uri="$(awk '/^URIs:/ && $2 !~ /security/ { print $2; exit }' "$f")"
        [ -n "$uri" ] && { echo "$uri"; return; }
    done
    uri="$(awk '$1 == "deb" && $0 !~ /security/ { for (i = 2; i <= NF; i++) if ($i ~ /^https?:/) { print $i; exit } }' \
        /etc/apt/sources.list 2>/dev/null || true)"
    echo "${uri:-http://deb.debian.org/debian}"
}

if [ ! -f "$STAMP" ]; then
    unmount_all
    if [ -n "$(mounted_under "$ROOTFS")" ]; then die "something is still mounted under $ROOTFS; not removing it"; fi
    if [ -e "$ROOTFS" ]; then
        say "removing the unfinished chroot $ROOTFS"
        rm -rf --one-file-system "$ROOTFS"
    fi
    if ! command -v debootstrap >/dev/null 2>&1; then
        say "installing debootstrap on the host"
        DEBIAN_FRONTEND=noninteractive apt-get update
        DEBIAN_FRONTEND=noninteractive apt-get install -y debootstrap
    fi
    MIRROR="$(mirror)"
    say "debootstrap $SUITE from $MIRROR into $ROOTFS (about a minute)"
    run debootstrap --variant=minbase "$SUITE" "$ROOTFS" "$MIRROR"
    echo "$SUITE $MIRROR $(date -u +%FT%TZ)" >"$STAMP"
fi

# ---- 2. mounts, network and certificates --------------------------------------------------------
mount -t proc proc "$ROOTFS/proc"
mount --rbind /sys "$ROOTFS/sys"; mount --make-rslave "$ROOTFS/sys"
mount --rbind /dev "$ROOTFS/dev"; mount --make-rslave "$ROOTFS/dev"
cp -L /etc/resolv.conf "$ROOTFS/etc/resolv.conf" 2>/dev/null || true
# the host's CA bundle (it may hold a proxy's CA that trixie's ca-certificates lacks), for pip
HOST_CA=/etc/ssl/certs/ca-certificates.crt
CA_IN=/usr/local/share/subdiv-host-ca.crt
if [ -f "$HOST_CA" ]; then cp -L "$HOST_CA" "$ROOTFS$CA_IN"; fi
mkdir -p "$ROOTFS/etc"
printf '[global]\ncert = %s\n' "$CA_IN" >"$ROOTFS/etc/pip.conf"

IN_ROOT=(chroot "$ROOTFS" /usr/bin/env -i HOME=/root
         PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
         LANG=C.UTF-8 DEBIAN_FRONTEND=noninteractive PIP_CERT="$CA_IN" REQUESTS_CA_BUNDLE="$CA_IN"
         SSL_CERT_FILE="$CA_IN" CI="${CI:-}")
in_root() { "${IN_ROOT[@]}" "$@"; }

# ---- 3. packages: install whichever of the list are missing ------------------------------------
mapfile -t PACKAGES < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$PKGLIST" | tr -s ' \t' '\n' | sed '/^$/d')
missing=()
for p in "${PACKAGES[@]}"; do
    status="$(in_root dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)"
    [ "$status" = "install ok installed" ] || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
    say "installing in the chroot: ${missing[*]}"
    run "${IN_ROOT[@]}" dpkg --configure -a     # finishes an install that was interrupted
    run "${IN_ROOT[@]}" apt-get update
    run "${IN_ROOT[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
    run "${IN_ROOT[@]}" apt-get clean
fi

# ---- 4. the checkout, as CI sees it --------------------------------------------------------------
say "copying the checkout into $WORK"
rm -rf --one-file-system "$ROOTFS$WORK"
mkdir -p "$ROOTFS$WORK"
if git -C "$SRC" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    (cd "$SRC" && git ls-files -z --cached --others --exclude-standard \
        | while IFS= read -r -d '' f; do if [ -e "$f" ] || [ -L "$f" ]; then printf '%s\0' "$f"; fi; done \
        | tar --null -T - -cf -) | tar -xf - -C "$ROOTFS$WORK"
else                                # not a git checkout (an unpacked archive): all of it
    (cd "$SRC" && tar --exclude=./.git -cf - .) | tar -xf - -C "$ROOTFS$WORK"
fi
(cd "$ROOTFS$WORK" && git -C "$SRC" rev-parse HEAD >.freecad1-head 2>/dev/null || true)

# ---- 5. the command ------------------------------------------------------------------------------
[ "$#" -gt 0 ] || set -- make test
say "running in FreeCAD $(in_root dpkg-query -W -f='${Version}' freecad-python3 2>/dev/null || echo '?'): $*"
rc=0
run "${IN_ROOT[@]}" /bin/sh -c 'cd "$0" && exec "$@"' "$WORK" "$@" || rc=$?
say "exit $rc"
exit "$rc"
