#!/usr/bin/env bash
# in_netns.sh CMD [ARGS...]: runs CMD in a private network namespace with only loopback up
# and a private 64 MB tmpfs on /dev/shm (Fast DDS's shared-memory transport lives there; a
# network namespace alone does not isolate /dev/shm, and a too-small one ends in SIGBUS).
# Every DDS test runs through this, so no test packet can leave the machine whatever the
# profile. Needs root (or unprivileged user namespaces: then add --map-root-user).
set -euo pipefail
if [[ $# -eq 0 ]]; then
  echo "usage: in_netns.sh CMD [ARGS...]" >&2
  exit 2
fi
userns=()
if [[ $(id -u) -ne 0 ]]; then userns=(--user --map-root-user); fi
exec unshare "${userns[@]}" --net --mount --propagation private sh -c '
  set -e
  mount -t tmpfs -o size=64m tmpfs /dev/shm
  ip link set lo up
  exec "$@"' in_netns "$@"
