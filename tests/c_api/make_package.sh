#!/bin/sh
# Test fixture: exports a copy of the sample character as a package for the C ABI test.
# usage: make_package.sh STANDEE_CLI SOURCE_DIR OUT_DIR
set -e
cli="$1"; source="$2"; out="$3"
rm -rf "$out" && mkdir -p "$out"
cp -r "$source/projects/mannequin/drawings" "$out/drawings"
cp "$source/projects/mannequin/mannequin.json" "$out/mannequin.json"
"$cli" export "$out/mannequin.json" -o "$out/mannequin.stdpkg"
