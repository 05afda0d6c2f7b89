#!/bin/sh
# Re-baselines the golden renders (tests/data/golden/mannequin_<azimuth>.png and the animated
# mannequin's animated_<clip>_<azimuth>_<time>.png): builds a copy of
# the mannequin sample in WORK_DIR and renders every azimuth of tests/data/golden/azimuths.txt
# exactly as tests/app/golden_test.cpp does. Run it through the build: `cmake --build build
# --target rebaseline_golden`, then look at the new images (git diff shows which changed) and
# commit them with the change that explains them.
# usage: rebaseline_golden.sh STANDEE_CLI SOURCE_DIR WORK_DIR
set -e
cli="$1"; source="$2"; work="$3"
golden="$source/tests/data/golden"
rm -rf "$work" && mkdir -p "$work"
cp -r "$source/projects/mannequin/drawings" "$work/drawings"
cp "$source/projects/mannequin/mannequin.json" "$work/mannequin.json"
"$cli" build "$work/mannequin.json" > /dev/null
grep -v '^#' "$golden/azimuths.txt" | while read -r azimuth; do
  [ -n "$azimuth" ] || continue
  "$cli" render "$work/mannequin.json" --azimuth "$azimuth" --ortho --size 256x256 -o "$golden/mannequin_$azimuth.png"
done
# The animated mannequin (as the animated_package fixture makes it) and the poses of animated.txt.
animated="$work/animated"
mkdir -p "$animated"
cp -r "$work/drawings" "$work/mannequin.build" "$work/mannequin.json" "$animated/"
"$cli" mannequin-clips "$animated/mannequin.json" > /dev/null
"$cli" export "$animated/mannequin.json" -o "$animated/animated.stdpkg" > /dev/null
grep -v '^#' "$golden/animated.txt" | while read -r clip azimuth time; do
  [ -n "$time" ] || continue
  "$cli" render "$animated/animated.stdpkg" --azimuth "$azimuth" --ortho --size 256x256 --clip "$clip" --time "$time" \
    -o "$golden/animated_${clip}_${azimuth}_${time}.png"
done
