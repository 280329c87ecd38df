#!/usr/bin/env bash
# Runs COMMAND inside a clean root made by scripts/setup_clean_roots.sh (a chroot holding Blender's
# bpy and none of the project's Debian packages), with /proc, a minimal /dev, /dev/shm and a fresh
# /tmp, and each HOST_DIR bound at the same absolute path inside (so paths given to COMMAND mean the
# same thing in and out). The environment inside is only PATH, HOME, LANG and the --env ones, so
# nothing of the host (PYTHONPATH, LD_LIBRARY_PATH, pip settings) leaks into what is tested.
#
#   scripts/in_clean_root.sh ROOT [--bind HOST_DIR[:ro]]... [--env NAME=VALUE]... -- COMMAND...
#
# Exits with COMMAND's status (2 for a usage error). Needs root: chroot and mount do.
set -euo pipefail

usage() {
  echo "usage: $0 ROOT [--bind HOST_DIR[:ro]]... [--env NAME=VALUE]... -- COMMAND..." >&2
  exit 2
}
[[ $# -ge 1 ]] || usage
[[ $(id -u) -eq 0 ]] || { echo "in_clean_root: needs root (chroot and mount)" >&2; exit 2; }

# In a private mount namespace the mounts below exist only for this process tree: the kernel drops
# them when it ends, however it ends (kill -9 included), and the host's mount table never sees
# them. Where unshare is refused (a container without CAP_SYS_ADMIN over it) the trap below is
# the only cleanup.
if [[ -z "${IN_CLEAN_ROOT_NAMESPACE:-}" ]] && unshare --mount --propagation private true 2>/dev/null; then
  IN_CLEAN_ROOT_NAMESPACE=1 exec unshare --mount --propagation private "$(realpath "$0")" "$@"
fi

root=$(realpath -e "$1") || usage
shift
[[ "$root" != / && -x "$root/bin/sh" ]] || { echo "in_clean_root: $root is no root file system" >&2; exit 2; }

binds=() # HOST_DIR or HOST_DIR:ro
environment=(PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8)
while [[ $# -gt 0 && "$1" != -- ]]; do
  case "$1" in
    --bind) [[ $# -ge 2 ]] || usage; binds+=("$2"); shift 2 ;;
    --env) [[ $# -ge 2 && "$2" == *=* ]] || usage; environment+=("$2"); shift 2 ;;
    *) usage ;;
  esac
done
[[ $# -ge 2 ]] || usage
shift # the --

mounted=()
cleanup() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    # A process COMMAND left behind can keep a mount busy; detaching it still frees the path.
    umount "${mounted[i]}" 2>/dev/null || umount --lazy "${mounted[i]}" || true
  done
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

mount_at() { # mount_at TARGET MOUNT-ARGS...
  mount "${@:2}" "$1"
  mounted+=("$1")
}

mount_at "$root/proc" -t proc proc
# A /dev of its own rather than the host's: no disks, no GPUs, just what programs take for granted.
mount_at "$root/dev" -t tmpfs -o mode=755,nosuid clean-root-dev
for node in null:1:3 zero:1:5 full:1:7 random:1:8 urandom:1:9 tty:5:0; do
  IFS=: read -r name major minor <<<"$node"
  mknod -m 666 "$root/dev/$name" c "$major" "$minor"
done
ln -s /proc/self/fd "$root/dev/fd"
ln -s /proc/self/fd/0 "$root/dev/stdin"
ln -s /proc/self/fd/1 "$root/dev/stdout"
ln -s /proc/self/fd/2 "$root/dev/stderr"
mkdir "$root/dev/shm" "$root/dev/pts"
mount_at "$root/dev/shm" -t tmpfs -o mode=1777,nosuid,nodev clean-root-shm
mount_at "$root/tmp" -t tmpfs -o mode=1777,nosuid,nodev clean-root-tmp

for bind in "${binds[@]}"; do
  host_dir=${bind%:ro}
  host_dir=$(realpath -e "$host_dir") || { echo "in_clean_root: no such directory: ${bind%:ro}" >&2; exit 2; }
  mkdir -p "$root$host_dir"
  # An absolute symlink inside the root would send the mount point out onto the host.
  case "$(realpath "$root$host_dir")/" in
    "$root"/*) ;;
    *) echo "in_clean_root: $root$host_dir leads out of the root" >&2; exit 2 ;;
  esac
  mount_at "$root$host_dir" --bind "$host_dir"
  if [[ "$bind" == *:ro ]]; then
    mount -o remount,bind,ro "$root$host_dir" # a bind mount takes ro only from a remount
  fi
done

# In the background so that a TERM or INT to this script reaches COMMAND at once (bash runs traps
# only between commands) and the unmounting waits for COMMAND to end; <&0 keeps stdin, which an
# asynchronous command would otherwise get from /dev/null.
chroot "$root" /usr/bin/env -i "${environment[@]}" "$@" <&0 &
child=$!
trap 'kill -TERM "$child" 2>/dev/null || true' INT TERM
status=0
wait "$child" || status=$?
while kill -0 "$child" 2>/dev/null; do # a signal cut the wait short: wait on for COMMAND's status
  status=0
  wait "$child" || status=$?
done
exit "$status"
