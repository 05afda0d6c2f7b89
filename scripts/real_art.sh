#!/usr/bin/env bash
# Real art to develop and measure on (issue #17 item 8): Debian's freedroidrpg-data package holds
# characters rendered from 3D by other people — Tux in separate layers, 16 directions, and one-part
# droids, 8 directions. This script downloads the package into a cache outside the repository and
# converts a standing frame of each character into Standee's layer-folder layout (docs/import.md):
# DIR/<part>/<view>.png, every layer of a character on one common canvas. The art is GPL (like
# Standee) but large: nothing converted here is committed; the script regenerates it.
#
#   scripts/real_art.sh [convert] [OUT]   convert (default OUT: $STANDEE_ART_CACHE/converted)
#   scripts/real_art.sh contact [OUT]     contact sheets of every direction, for checking the convention
#                                         (OUT/contact; directions.png is the one docs/real_art.md shows)
#   scripts/real_art.sh list [OUT]        the converted character folders, one a line
#
#   STANDEE_ART_CACHE   cache folder (default ~/.cache/standee/real-art); holds the .deb and its
#                       extraction in x/ (an existing extraction there is used as it is)
#
# Output, per character NAME (tux, droid-123, ...):
#   OUT/NAME/<part>/<view>.png          the eight views Standee imports
#   OUT/NAME-truth/<part>/<deg>.png     Tux only: the eight odd directions, the true in-between
#                                       drawings at the zone centres (22.5°, 67.5°, ... 337.5°)
#   OUT/NAME-truth/whole/<deg>.png      those composited in the game's draw order
#   OUT/NAME-truth/views/<deg>.png      the whole character at the eight view azimuths (0°, 45°, ...)
#
# Geometry. atlas.txt lists "* SHEET.png size W H" headers and sprite lines "NAME x y w h off OX OY":
# the sprite is the rectangle (x, y, w, h) of SHEET, and (OX, OY) is its top-left corner relative to
# the character's anchor (its feet on the ground). A character's canvas holds every sprite used, in
# every direction, with the anchor at the canvas's horizontal centre (where `standee-cli import`
# puts it) and a margin of $margin px; each sprite is drawn at anchor + off.
#
# Direction convention, checked by eye on the contact sheets that `contact` writes (tux.png: rot_00
# to rot_15 of the standing frame in two labelled rows of 8; droid-NAME.png: rot_00 to rot_07).
# Tux (16 directions) and the droids (8) number their directions the same way:
#   - rot_00 faces the viewer: Tux's face, beak and white belly; the red guard's face; droid 123's
#     red front light. So index 0 is Standee's `front`.
#   - a rising index turns the character so that it faces screen-right next: Tux rot_04 and droid
#     rot_02 are profiles with the beak / face to the screen-right, Tux rot_08 and droid rot_04 show
#     the back (no face, Tux's black back), Tux rot_12 and droid rot_06 face screen-left.
#   - Standee's `right` view (90°) sees the character's right side: its facing direction +z projects
#     onto +x of the canvas for a viewer at azimuth 90°, so the character faces screen-right. So
#       azimuth = 22.5°·index for Tux, 45°·index for the droids:
#       Tux rot_00 front 0°, rot_02 front_right 45°, rot_04 right 90°, rot_06 rear_right 135°,
#       rot_08 rear 180°, rot_10 rear_left 225°, rot_12 left 270°, rot_14 front_left 315°, and the
#       odd indices are the zone centres, rot_01 22.5°, rot_03 67.5°, ... rot_15 337.5°.
#       Droids: rot_00 front, rot_01 front_right, ..., rot_07 front_left.
#   - Handedness cross-check: in the front view the character's right hand is on the −x (left) side
#     of the canvas. Tux holds the sword in his right flipper (the weapon arm): in rot_00 the sword is
#     on the screen-left and the shield on the screen-right, and in rot_04 (`right`) the sword arm is
#     the near one, drawn over the body, the shield behind it; in rot_12 (`left`) the shield is near.
#   The game renders its sprites with the camera of its isometric view, looking down at about 30°,
#   not at elevation 0 as Standee's views assume: the feet are seen from above.
# Tux's layers (motion class 1hmelee, the default equipment plus a sword and a shield): head
# iso_head, torso iso_torso, feet iso_feet, weaponarm iso_weaponarm, weapon iso_sword, shield
# iso_standard_shield (which replaces the bare shield arm iso_shieldarm and includes the arm).
# Frame: phase 24, the game's standing keyframe (data/base/tuxrender_specs.lua,
# `standing_keyframe = 24`; it exists for every part in all 16 directions). The truth composites use
# the game's 1hmelee part order per direction (tuxrender_specs.lua, `tux_ordering`).
# Droids: frame stand-00 of the "stand" animation.
set -euo pipefail

cache=${STANDEE_ART_CACHE:-$HOME/.cache/standee/real-art}
margin=2
droids=(123 302 614 red_guard)
tux_parts=(head:head/iso_head torso:torso/iso_torso feet:feet/iso_feet weaponarm:weaponarm/iso_weaponarm
  weapon:weapon/iso_sword shield:shield/iso_standard_shield)
tux_phase=24
views=(front front_right right rear_right rear rear_left left front_left)

die() {
  echo "real_art.sh: $*" >&2
  exit 1
}

command -v convert > /dev/null || die "ImageMagick's convert is missing (apt-get install imagemagick)"

graphics_dir() { echo "$cache/x/usr/share/freedroidrpg/data/graphics"; }

fetch_package() {
  if [[ -d "$(graphics_dir)/tux_motion_parts" ]]; then return; fi
  mkdir -p "$cache"
  local deb
  deb=$(find "$cache" -maxdepth 1 -name 'freedroidrpg-data_*.deb' | head -n1)
  if [[ -z "$deb" ]]; then
    echo "== downloading freedroidrpg-data into $cache (about 230 MB)"
    (cd "$cache" && apt-get download freedroidrpg-data) ||
      die "apt-get download freedroidrpg-data failed (is the package index current? apt-get update)"
    deb=$(find "$cache" -maxdepth 1 -name 'freedroidrpg-data_*.deb' | head -n1)
    [[ -n "$deb" ]] || die "apt-get download left no freedroidrpg-data_*.deb in $cache"
  fi
  echo "== extracting $(basename "$deb")"
  dpkg-deb -x "$deb" "$cache/x"
  [[ -d "$(graphics_dir)/tux_motion_parts" ]] || die "$deb holds no graphics/tux_motion_parts"
}

# Prints "SHEET X Y W H OX OY" of sprite NAME in ATLAS (dir/atlas.txt); fails when it is missing.
sprite() {
  local atlas=$1 name=$2
  awk -v want="$name" '
    $1 == "*" { sheet = $2; next }
    $1 == want && $6 == "off" { print sheet, $2, $3, $4, $5, $7, $8; found = 1; exit }
    END { if (!found) exit 1 }' "$atlas" || die "$atlas has no sprite $name"
}

# Canvas "W H AX AY" holding every sprite line given on stdin ("SHEET X Y W H OX OY"), the anchor
# AX at the horizontal centre.
canvas_for() {
  awk -v m="$margin" '
    { l = $6; r = $6 + $4; t = $7; b = $7 + $5
      if (NR == 1 || l < L) L = l; if (NR == 1 || r > R) R = r
      if (NR == 1 || t < T) T = t; if (NR == 1 || b > B) B = b }
    END { half = (-L > R ? -L : R) + m
          printf "%d %d %d %d\n", 2 * half, B - T + 2 * m, half, -T + m }'
}

# place OUT W H AX AY DIR "SHEET X Y W H OX OY": one sprite of DIR's sheets on an empty canvas.
place() {
  local out=$1 cw=$2 ch=$3 ax=$4 ay=$5 dir=$6
  local sheet x y w h ox oy
  read -r sheet x y w h ox oy <<< "$7"
  mkdir -p "$(dirname "$out")"
  convert -size "${cw}x${ch}" xc:none \( "$dir/$sheet" -crop "${w}x${h}+${x}+${y}" +repage \) \
    -geometry "+$((ax + ox))+$((ay + oy))" -composite -strip -define png:color-type=6 "$out"
}

# composite OUT LAYER...: the layers (same canvas) drawn in the order given.
composite() {
  local out=$1
  shift
  mkdir -p "$(dirname "$out")"
  convert "$1" "${@:2}" -background none -flatten -strip -define png:color-type=6 "$out"
}

# The view or truth azimuth, in tenths of a degree, of Tux's direction index (22.5° steps).
tux_azimuth_tenths() { echo $((225 * $1)); }
tenths_name() { # 675 -> 67.5, 900 -> 90
  local t=$1
  if ((t % 10 == 0)); then echo $((t / 10)); else echo "$((t / 10)).$((t % 10))"; fi
}
view_of_azimuth_tenths() { echo "${views[$(($1 / 450))]}"; }

# Game part order of 1hmelee Tux per direction (tuxrender_specs.lua; phase 24 is outside the
# rotation-1 special case for phases 0-10). The game's "shieldarm" slot is our "shield" layer.
tux_order() {
  local r=$1
  case $r in
    0) echo feet torso head shield weapon weaponarm ;;
    1 | 2 | 3 | 4 | 5 | 6) echo feet shield torso head weapon weaponarm ;;
    7) echo feet shield torso weapon weaponarm head ;;
    8) echo feet shield weapon torso weaponarm head ;;
    9 | 10 | 11) echo feet weapon weaponarm torso shield head ;;
    *) echo feet weaponarm weapon torso shield head ;;
  esac
}

convert_tux() {
  local out=$1 g tmp
  g="$(graphics_dir)/tux_motion_parts/1hmelee"
  tmp=$(mktemp -d)
  local -A lines=()
  local entry part item r
  for entry in "${tux_parts[@]}"; do
    part=${entry%%:*}
    item=${entry#*:}
    for r in $(seq 0 15); do
      lines[$part.$r]=$(sprite "$g/$item/atlas.txt" "$(printf 'tux_rot_%02d_phase_%02d.png' "$r" "$tux_phase")")
    done
  done
  local cw ch ax ay
  read -r cw ch ax ay < <(printf '%s\n' "${lines[@]}" | canvas_for)
  rm -rf "$out/tux" "$out/tux-truth"
  local az name
  for r in $(seq 0 15); do
    az=$(tux_azimuth_tenths "$r")
    for entry in "${tux_parts[@]}"; do
      part=${entry%%:*}
      item=${entry#*:}
      if ((az % 450 == 0)); then
        place "$out/tux/$part/$(view_of_azimuth_tenths "$az").png" "$cw" "$ch" "$ax" "$ay" "$g/$item" "${lines[$part.$r]}"
      else
        place "$out/tux-truth/$part/$(tenths_name "$az").png" "$cw" "$ch" "$ax" "$ay" "$g/$item" "${lines[$part.$r]}"
      fi
      place "$tmp/$part.$r.png" "$cw" "$ch" "$ax" "$ay" "$g/$item" "${lines[$part.$r]}"
    done
    local layers=()
    for part in $(tux_order "$r"); do layers+=("$tmp/$part.$r.png"); done
    if ((az % 450 == 0)); then name=views; else name=whole; fi
    composite "$out/tux-truth/$name/$(tenths_name "$az").png" "${layers[@]}"
  done
  rm -rf "$tmp"
  echo "tux: ${cw}x${ch} canvas, anchor ($ax, $ay), ${#tux_parts[@]} layers, phase $tux_phase"
}

convert_droid() {
  local out=$1 droid=$2 dir r
  dir="$(graphics_dir)/droids/$droid"
  [[ -f "$dir/atlas.txt" ]] || die "no droid $droid in $(graphics_dir)/droids"
  local -a lines=()
  for r in $(seq 0 7); do lines[r]=$(sprite "$dir/atlas.txt" "$(printf 'enemy_rot_%02d_stand-00.png' "$r")"); done
  local cw ch ax ay
  read -r cw ch ax ay < <(printf '%s\n' "${lines[@]}" | canvas_for)
  rm -rf "$out/droid-$droid"
  for r in $(seq 0 7); do
    # azimuth = 45°·index: the game's index is the view index
    place "$out/droid-$droid/body/${views[r]}.png" "$cw" "$ch" "$ax" "$ay" "$dir" "${lines[r]}"
  done
  echo "droid-$droid: ${cw}x${ch} canvas, anchor ($ax, $ay), stand-00"
}

# Contact sheets: every direction of the game's own numbering, labelled rot_NN, in index order
# (rows of 8; without the DejaVu font the labels are left out and the order is the only key).
label() { # label IN OUT TEXT
  local font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
  if [[ -f $font ]]; then
    convert "$1" -gravity north -splice 0x18 -font "$font" -pointsize 14 -annotate +0+1 "$3" "$2"
  else
    convert "$1" -gravity north -splice 0x18 "$2"
  fi
}

# The small sheet docs/real_art.md shows: Tux's 16 directions and 4 of the red guard's 8 at 1x, each
# labelled with the game's index and what Standee makes of it (a view, or a zone centre's azimuth).
directions() {
  local out=$1 tmp=$2 r az name cw ch ax ay
  local -a tiles=()
  read -r cw ch ax ay < <(for r in $(seq 0 15); do
    for entry in "${tux_parts[@]}"; do
      sprite "$(graphics_dir)/tux_motion_parts/1hmelee/${entry#*:}/atlas.txt" \
        "$(printf 'tux_rot_%02d_phase_%02d.png' "$r" "$tux_phase")"
    done
  done | canvas_for)
  for r in $(seq 0 15); do
    local layers=()
    for part in $(tux_order "$r"); do
      for entry in "${tux_parts[@]}"; do
        [[ ${entry%%:*} == "$part" ]] || continue
        place "$tmp/dp.$part.$r.png" "$cw" "$ch" "$ax" "$ay" "$(graphics_dir)/tux_motion_parts/1hmelee/${entry#*:}" \
          "$(sprite "$(graphics_dir)/tux_motion_parts/1hmelee/${entry#*:}/atlas.txt" \
            "$(printf 'tux_rot_%02d_phase_%02d.png' "$r" "$tux_phase")")"
        layers+=("$tmp/dp.$part.$r.png")
      done
    done
    convert -size "${cw}x${ch}" xc:white "${layers[@]}" -flatten "$tmp/small.$r.png"
    az=$(tux_azimuth_tenths "$r")
    if ((az % 450 == 0)); then name=$(view_of_azimuth_tenths "$az"); else name="$(tenths_name "$az")°"; fi
    label "$tmp/small.$r.png" "$tmp/dir.$r.png" "$(printf %02d "$r") $name"
    tiles+=("$tmp/dir.$r.png")
  done
  local dir guard=()
  dir="$(graphics_dir)/droids/red_guard"
  for r in 0 2 4 6; do
    place "$tmp/g.$r.png" "$cw" 124 "$ax" 108 "$dir" "$(sprite "$dir/atlas.txt" "$(printf 'enemy_rot_%02d_stand-00.png' "$r")")"
    convert "$tmp/g.$r.png" -background white -flatten "$tmp/gw.$r.png"
    label "$tmp/gw.$r.png" "$tmp/gl.$r.png" "$(printf %02d "$r") ${views[r]}"
    guard+=("$tmp/gl.$r.png")
  done
  convert \( "${tiles[@]:0:8}" +append \) \( "${tiles[@]:8:8}" +append \) \( "${guard[@]}" +append \) \
    -background white -append -strip PNG8:"$out/contact/directions.png" # a palette: small enough for docs
}

contact() {
  local out=$1 tmp g r part item entry
  tmp=$(mktemp -d)
  g="$(graphics_dir)/tux_motion_parts/1hmelee"
  mkdir -p "$out/contact"
  local -a tiles=()
  for r in $(seq 0 15); do
    local layers=()
    for part in $(tux_order "$r"); do
      for entry in "${tux_parts[@]}"; do
        [[ ${entry%%:*} == "$part" ]] || continue
        item=${entry#*:}
        place "$tmp/$part.$r.png" 120 140 60 120 "$g/$item" \
          "$(sprite "$g/$item/atlas.txt" "$(printf 'tux_rot_%02d_phase_%02d.png' "$r" "$tux_phase")")"
        layers+=("$tmp/$part.$r.png")
      done
    done
    composite "$tmp/tux.$r.png" "${layers[@]}"
    convert "$tmp/tux.$r.png" -background white -flatten -scale 200% "$tmp/big.$r.png"
    label "$tmp/big.$r.png" "$tmp/tile.$r.png" "rot_$(printf %02d "$r")"
    tiles+=("$tmp/tile.$r.png")
  done
  convert \( "${tiles[@]:0:8}" +append \) \( "${tiles[@]:8:8}" +append \) -append "$out/contact/tux.png"
  local droid
  for droid in "${droids[@]}"; do
    local dir
    dir="$(graphics_dir)/droids/$droid"
    tiles=()
    for r in $(seq 0 7); do
      place "$tmp/d.$r.png" 160 200 80 170 "$dir" "$(sprite "$dir/atlas.txt" "$(printf 'enemy_rot_%02d_stand-00.png' "$r")")"
      convert "$tmp/d.$r.png" -background white -flatten "$tmp/big.$r.png"
      label "$tmp/big.$r.png" "$tmp/tile.$r.png" "rot_$(printf %02d "$r")"
      tiles+=("$tmp/tile.$r.png")
    done
    convert "${tiles[@]}" +append "$out/contact/droid-$droid.png"
  done
  directions "$out" "$tmp"
  rm -rf "$tmp"
  echo "contact sheets in $out/contact"
}

cmd=convert
case "${1:-}" in
  convert | contact | list)
    cmd=$1
    shift
    ;;
  -h | --help)
    sed -n '2,/^set -euo/p' "$0" | sed '$d'
    exit 0
    ;;
esac
out=${1:-$cache/converted}
case $cmd in
  list)
    for name in tux "${droids[@]/#/droid-}"; do [[ -d "$out/$name" ]] && echo "$out/$name"; done
    exit 0
    ;;
esac
fetch_package
mkdir -p "$out"
case $cmd in
  contact) contact "$out" ;;
  convert)
    convert_tux "$out"
    for droid in "${droids[@]}"; do convert_droid "$out" "$droid"; done
    echo "converted into $out"
    ;;
esac
