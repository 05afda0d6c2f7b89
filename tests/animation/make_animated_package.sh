#!/bin/sh
# Test fixture: the animated mannequin (blink frames, clips idle and walk), made from the
# mannequin_package fixture's built copy of the sample so that only the blink transitions are
# built, then exported as a package.
# usage: make_animated_package.sh STANDEE_CLI MANNEQUIN_DIR OUT_DIR
set -e
cli="$1"; mannequin="$2"; out="$3"
rm -rf "$out" && mkdir -p "$out"
cp -r "$mannequin/drawings" "$out/drawings"
cp -r "$mannequin/mannequin.build" "$out/mannequin.build"
cp "$mannequin/mannequin.json" "$out/mannequin.json"
"$cli" mannequin-clips "$out/mannequin.json"
"$cli" export "$out/mannequin.json" -o "$out/animated.stdpkg"
