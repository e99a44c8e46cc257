#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# A/B timing of two ICEDEM plugin builds on a shared, noisy machine.
#
#   bench/ab_plugins.sh pair  DIR_A DIR_B DATA STEPS ROUNDS
#       both plugins (ICEDEM_PLUGIN_DIR=DIR_A / DIR_B) run bench/in.icedem on DATA at
#       the same time, 1 rank each, ROUNDS times: they share the machine's state, so
#       their ratio is robust to other jobs (run DIR_A against itself for the pairing bias)
#   bench/ab_plugins.sh lanes DIR_A DIR_B DATA STEPS
#       bench/in.bpm (bpm/rotational) runs once in one lane while the other lane
#       alternates A and B on the same lattice until it ends: icedem/bpm ratios of
#       both plugins under the same conditions
#
# DATA: a lattice of bench/make_lattice.py. Prints loop times (and Bond, Modify rows).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
L=${LMP:-$here/../.venv/bin/lmp}
mode=$1 A=$2 B=$3 data=$4 steps=$5
tmp=$(mktemp -d)
loop() { grep 'Loop time' "$1" | awk '{print $4}'; }
rows() { grep -E '^(Bond|Modify) ' "$1" | awk '{printf "%s %s ", $1, $3}'; }
if [ "$mode" = pair ]; then
  for r in $(seq 1 "$6"); do
    ICEDEM_PLUGIN_DIR=$A $L -in "$here/in.icedem" -var data "$data" -var steps "$steps" -log "$tmp/A.$r" > /dev/null 2>&1 &
    ICEDEM_PLUGIN_DIR=$B $L -in "$here/in.icedem" -var data "$data" -var steps "$steps" -log "$tmp/B.$r" > /dev/null 2>&1 &
    wait
    a=$(loop "$tmp/A.$r") b=$(loop "$tmp/B.$r")
    echo "round $r  A $a ($(rows "$tmp/A.$r"))  B $b ($(rows "$tmp/B.$r"))  B/A $(awk "BEGIN{printf \"%.3f\", $b/$a}")"
  done
elif [ "$mode" = lanes ]; then
  $L -in "$here/in.bpm" -var data "$data" -var steps "$steps" -log "$tmp/bpm" > /dev/null 2>&1 &
  p=$! k=0 sa=0 sb=0
  while kill -0 $p 2>/dev/null; do
    k=$((k + 1))
    ICEDEM_PLUGIN_DIR=$A $L -in "$here/in.icedem" -var data "$data" -var steps "$steps" -log "$tmp/A.$k" > /dev/null 2>&1
    ICEDEM_PLUGIN_DIR=$B $L -in "$here/in.icedem" -var data "$data" -var steps "$steps" -log "$tmp/B.$k" > /dev/null 2>&1
    sa=$(awk "BEGIN{print $sa + $(loop "$tmp/A.$k")}") sb=$(awk "BEGIN{print $sb + $(loop "$tmp/B.$k")}")
  done
  t=$(loop "$tmp/bpm")
  echo "bpm/rotational $t s; A mean $(awk "BEGIN{printf \"%.3f\", $sa/$k}") s (bpm/A $(awk "BEGIN{printf \"%.2f\", $t*$k/$sa}")); B mean $(awk "BEGIN{printf \"%.3f\", $sb/$k}") s (bpm/B $(awk "BEGIN{printf \"%.2f\", $t*$k/$sb}")); $k pairs"
else
  echo "usage: $0 pair|lanes DIR_A DIR_B DATA STEPS [ROUNDS]" >&2
  exit 2
fi
rm -rf "$tmp"
