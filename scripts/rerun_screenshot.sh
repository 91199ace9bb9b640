#!/usr/bin/env bash
# Screenshot of a walk in the native Rerun viewer, without a display and without a hover
# tooltip (docs/images/rerun_walk.png):
#
#   rh2-sim walk --rerun /tmp/walk.rrd
#   bash scripts/rerun_screenshot.sh /tmp/walk.rrd docs/images/rerun_walk.png
#
# Needs (Debian): xvfb xdotool mesa-vulkan-drivers imagemagick. The viewer renders with
# Mesa's software Vulkan driver (lavapipe; its OpenGL path lacks R32Float targets) in a
# virtual X server; the pointer is parked on the empty top bar first, since the X server
# starts it mid-screen, over the robot, where the viewer shows a hover tooltip. Xvfb runs
# with -noreset so the parked pointer survives between clients. The viewer takes the shot
# at twice the window size; it is scaled to 1600x1000.
set -euo pipefail
rrd=${1:?usage: rerun_screenshot.sh RECORDING.rrd OUT.png}
out=${2:?usage: rerun_screenshot.sh RECORDING.rrd OUT.png}
display=:${RERUN_SHOT_DISPLAY:-57}
tmp=$(mktemp -d)
Xvfb "$display" -screen 0 1600x1000x24 -noreset >"$tmp/xvfb.log" 2>&1 &
xvfb=$!
trap 'kill "$xvfb"; rm -rf "$tmp"' EXIT
sleep 2
DISPLAY=$display xdotool mousemove 300 15
DISPLAY=$display VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json \
  timeout 300 python -m rerun "$rrd" --bind 127.0.0.1 --renderer vulkan \
  --hide-welcome-screen --window-size 1600x1000 --screenshot-to "$tmp/shot.png" \
  >"$tmp/rerun.log" 2>&1
convert "$tmp/shot.png" -resize 1600x1000 "$out"
echo "wrote $out"
