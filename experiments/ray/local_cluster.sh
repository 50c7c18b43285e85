#!/usr/bin/env bash
# A Ray cluster on 127.0.0.1: a head without CPUs (it schedules, runs nothing) and W worker
# nodes of C CPUs each, every node a separate raylet as on separate machines.
#
#   experiments/ray/local_cluster.sh start [W] [C] [PORT]   # prints the address
#   experiments/ray/local_cluster.sh stop
#
# On a real cluster: `ray start --head --port=PORT` on the head machine and
# `ray start --address=HEAD:PORT` on each worker machine (see experiments/ray/README.md).
set -euo pipefail
cmd="${1:?start or stop}"
workers="${2:-2}"
cpus="${3:-1}"
port="${4:-6389}"
common=(--disable-usage-stats --object-store-memory=100000000)
export RAY_USAGE_STATS_ENABLED=0
case "$cmd" in
  start)
    ray start --head --node-ip-address=127.0.0.1 --port="$port" --num-cpus=0 \
      --include-dashboard=false "${common[@]}" >/dev/null
    for _ in $(seq "$workers"); do
      ray start --address="127.0.0.1:$port" --node-ip-address=127.0.0.1 --num-cpus="$cpus" \
        "${common[@]}" >/dev/null
    done
    echo "127.0.0.1:$port"
    ;;
  stop)
    ray stop --force >/dev/null 2>&1 || true
    ;;
  *)
    echo "usage: $0 start [W] [C] [PORT] | stop" >&2
    exit 2
    ;;
esac
