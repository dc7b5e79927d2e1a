#!/usr/bin/env bash
# The README's two commands, verbatim, as root, in a fresh Debian chroot, from a clone of
# this checkout's HEAD at /root/caustic with /root mode 0700 (tests/platforms/README.md).
#
#   sudo tests/platforms/run-in-chroot.sh [--fresh] [--setup RECIPE] [--first-only] SUITE DIR
#
#   SUITE         a Debian suite debootstrap knows: bookworm (12), trixie (13)
#   DIR           the chroot; made with debootstrap when it holds no system yet
#   --fresh       delete DIR first and debootstrap it again (the "fresh machine" of the README)
#   --setup FILE  a recipe (a script of this checkout, e.g. tests/platforms/ubuntu-22.04-set.sh)
#                 run in the chroot as root before the README's first command: it assembles
#                 another platform's versions from Debian's packages and PyPI
#   --first-only  run the README's first command only
#
# The commands are read from the clone's README.md (the two ```sh blocks under "## The two
# commands"), so this script cannot drift from it. They run in a login shell (so a recipe's
# /etc/profile.d file applies) with a minimal environment: HOME=/root, the standard PATH,
# LANG=C.UTF-8 and DEBIAN_FRONTEND=noninteractive (a fresh chroot has no terminal for debconf).
#
# Every mount (the chroot bound onto itself, /proc, /dev, /dev/pts, /dev/shm) is made in a
# private mount namespace (unshare): they vanish when this script ends, whatever ends it, and
# are unmounted explicitly before that. Needs root, debootstrap, unshare and git; the network
# to reach Debian's mirror (and PyPI, for the installer's formatter and the recipes). The
# machine's own local certificate authorities, if any, are added to the chroot's (for a
# network behind a TLS proxy); nothing else of the machine goes in.
set -euo pipefail

usage() {
    sed -n '2,/^set -euo/p' "$0" | sed -n 's/^# \{0,1\}//p' >&2
    exit 2
}

fresh=0 setup="" first_only=0
while (($#)); do
    case "$1" in
        --fresh) fresh=1 ;;
        --setup) setup="${2:?--setup needs a file}"; shift ;;
        --first-only) first_only=1 ;;
        -h | --help) usage ;;
        -*) echo "run-in-chroot.sh: unknown option $1" >&2; usage ;;
        *) break ;;
    esac
    shift
done
(($# == 2)) || usage
suite="$1"
dir="$(realpath -m "$2")"
mirror="${CAUSTIC_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
repo="$(git -C "$(dirname "$(realpath "$0")")" rev-parse --show-toplevel)"

[[ "$(id -u)" -eq 0 ]] || { echo "run-in-chroot.sh: run it as root (debootstrap, chroot, mount)" >&2; exit 2; }
[[ "$dir" != / && "$dir" != "$repo" ]] || { echo "run-in-chroot.sh: $dir: not a place for a chroot" >&2; exit 2; }
if [[ -n "$setup" && ! -f "$repo/$setup" ]]; then
    echo "run-in-chroot.sh: --setup $setup is not a file of this checkout" >&2
    exit 2
fi

if [[ -z "${CAUSTIC_CHROOT_NAMESPACE:-}" ]]; then
    # Never delete a tree with something mounted below it (a bound /dev would go with it).
    if findmnt -rn -o TARGET | grep -q -x -F -e "$dir" || findmnt -rn -o TARGET | grep -q -F "$dir/"; then
        echo "run-in-chroot.sh: something is mounted under $dir (findmnt | grep $dir); unmount it first" >&2
        exit 1
    fi
    if ((fresh)) && [[ -e "$dir" ]]; then
        echo "run-in-chroot.sh: deleting $dir"
        rm -rf --one-file-system "$dir"
    fi
    if [[ ! -x "$dir/bin/bash" ]]; then
        start=$SECONDS
        debootstrap --variant=minbase --include=git,sudo,ca-certificates "$suite" "$dir" "$mirror"
        echo "run-in-chroot.sh: debootstrap $suite in $((SECONDS - start)) s"
    fi
    again=()
    if [[ -n "$setup" ]]; then again+=(--setup "$setup"); fi
    if ((first_only)); then again+=(--first-only); fi
    CAUSTIC_CHROOT_NAMESPACE=1 exec unshare --mount --propagation private "$0" "${again[@]}" "$suite" "$dir"
fi

# ---- inside the private mount namespace --------------------------------------------------
cleanup() { umount -R "$dir" 2>/dev/null || true; }
trap cleanup EXIT
# The chroot's root a mount point of its own: bubblewrap's pivot_root refuses a root that is not.
mount --bind "$dir" "$dir"
mount -t proc proc "$dir/proc"
mount --bind /dev "$dir/dev"
mount --bind /dev/pts "$dir/dev/pts"
mount -t tmpfs -o mode=1777,nosuid,nodev shm "$dir/dev/shm"
cp -L /etc/resolv.conf "$dir/etc/resolv.conf"
# A machine whose HTTPS goes through a proxy with a local certificate authority (Debian's
# place for those: /usr/local/share/ca-certificates) lends it to the chroot, for PyPI.
if compgen -G "/usr/local/share/ca-certificates/*.crt" >/dev/null; then
    cp /usr/local/share/ca-certificates/*.crt "$dir/usr/local/share/ca-certificates/"
    chroot "$dir" update-ca-certificates >/dev/null
    echo "run-in-chroot.sh: this machine's local certificate authorities added to the chroot's"
fi

# A chroot shares this machine's process table, which a machine of its own does not: the
# grader's user mode kills its sandbox users' processes by uid, and its first sandbox user is
# the first free system uid (999), on the host too. So the chroot's system accounts, made
# from here on (the grader's sandbox users included), take uids and gids of 40000-40999,
# which no account of the host has: its kills stay in it, as on a machine of its own.
for key in UID GID; do
    sed -i -E "/^SYS_${key}_(MIN|MAX)\b/d" "$dir/etc/login.defs"
    printf 'SYS_%s_MIN 40000\nSYS_%s_MAX 40999\n' "$key" "$key" >> "$dir/etc/login.defs"
done

# The checkout's HEAD (what is committed), cloned where a user's would be: in root's home, 0700.
head="$(git -C "$repo" rev-parse HEAD)"
rm -rf --one-file-system "$dir/root/caustic"
git clone --quiet --no-checkout "$repo" "$dir/root/caustic"
git -C "$dir/root/caustic" checkout --quiet --detach "$head"
chmod 0700 "$dir/root"
echo "run-in-chroot.sh: $suite ($(. "$dir/etc/os-release" && echo "$PRETTY_NAME")), clone of $head at /root/caustic, /root mode $(stat -c %a "$dir/root")"

# The README's two commands: the one line of each of the first two ```sh blocks below the heading.
mapfile -t commands < <(awk '/^## The two commands/ { on = 1; next } on && /^## / { exit }
    on && /^```sh/ { block = 1; next } block && /^```/ { block = 0; next } block { print }' "$dir/root/caustic/README.md")
if ((${#commands[@]} != 2)); then
    echo "run-in-chroot.sh: README.md's \"## The two commands\" holds ${#commands[@]} command lines, not 2" >&2
    exit 1
fi

in_chroot() {
    chroot "$dir" /usr/bin/env -i HOME=/root USER=root LOGNAME=root TERM=dumb LANG=C.UTF-8 \
        PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin DEBIAN_FRONTEND=noninteractive \
        /bin/bash -lc "cd /root/caustic && $1"
}

status=0
if [[ -n "$setup" ]]; then
    echo "run-in-chroot.sh: recipe $setup"
    start=$SECONDS
    in_chroot "bash $setup" || { echo "run-in-chroot.sh: the recipe $setup failed" >&2; exit 1; }
    echo "run-in-chroot.sh: recipe done in $((SECONDS - start)) s"
fi
summary=()
for index in 0 1; do
    ((index == 0 || !first_only)) || break
    echo "run-in-chroot.sh: command $((index + 1)): ${commands[index]}"
    start=$SECONDS
    if in_chroot "${commands[index]}"; then code=0; else code=$?; fi
    summary+=("command $((index + 1)): exit $code in $((SECONDS - start)) s")
    echo "run-in-chroot.sh: ${summary[-1]}"
    if ((code != 0)); then status=$code; break; fi
done
echo "run-in-chroot.sh: $suite${setup:+ with $setup}: ${summary[*]}"
exit "$status"
