#!/bin/sh
# Writes imagemagick.psd: a PSD made by another program than ours (ImageMagick 6), for the PSD
# reader's test (ImportArt.PhotoshopFilesWrittenByImageMagickAreRead) and as a fuzz seed. Its
# layers are the test character of tests/core/authoring/import/import_art_test.cpp (bodyLayer,
# armLayer) in the front and right views, flat layers named "<part>/<view>", 8-bit RGB, RLE.
# Run from this folder; the output is committed.
set -e
work=$(mktemp -d)
layer() {  # name, then ImageMagick -draw arguments with their fills
  name=$1
  shift
  convert -size 40x32 xc:none "$@" "PNG32:$work/$name.png"
}
for view in 0 2; do
  layer "body$view" -fill "rgb(200,50,40)" -draw "rectangle $((8 + view)),10 $((21 + view)),29" \
    -fill "rgb(250,250,250)" -draw "rectangle $((10 + view)),12 $((12 + view)),14"
  layer "arm$view" -fill "rgba(40,60,220,0.78431373)" -draw "rectangle 26,$((12 + view)) 30,$((20 + view))"
done
# The first image is the flattened composite; the rest are the layers, bottom first.
convert "$work/body0.png" \( "$work/body0.png" -set label "body/front" \) \( "$work/arm0.png" -set label "upper_arm/front" \) \
  \( "$work/body2.png" -set label "body/right" \) \( "$work/arm2.png" -set label "upper_arm/right" \) imagemagick.psd
rm -r "$work"
