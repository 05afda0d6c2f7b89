#!/usr/bin/env bash
# Measures Standee on the real art that scripts/real_art.sh converts (issue #17, "Measured"): each
# character goes through `standee-cli import`, `lambda` and `build --report` as a new user would,
# with no painted masks or pins, and the build reports are summarised per character and in total:
# transitions between two present views, how many morph, how many are certified morphs with 0
# flipped triangles at every sampled t, the fallback reasons (shortened: names and numbers dropped),
# build wall time, the slowest transition and the slowest failing one.
#
#   scripts/real_art_measure.sh [--cli PATH] [--work DIR] [--propose-joints] [--page PAGE.md] [CHARACTER_DIR...]
#
#   --cli PATH          standee-cli to run (default: build/app/standee-cli of this checkout)
#   --work DIR          where projects and reports go (default: a new temporary folder; kept)
#   --propose-joints    also run `standee-cli propose-joints` before building
#   --page PAGE.md      then write the real-art page from the built characters (`standee-cli real-art`;
#                       docs/real_art.md is this page): turn strips, mid-turn ghosting, and IoU against
#                       the truth folder NAME-truth beside a character's folder where there is one
#   CHARACTER_DIR       layer folders (default: every character scripts/real_art.sh converted,
#                       converting them first if needed)
#
# Needs jq (Debian package jq) to read the reports.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cli=$root/build/app/standee-cli
work=""
propose=0
page=""
characters=()
while (($#)); do
  case $1 in
    --cli)
      cli=$2
      shift 2
      ;;
    --work)
      work=$2
      shift 2
      ;;
    --propose-joints)
      propose=1
      shift
      ;;
    --page)
      page=$2
      shift 2
      ;;
    -h | --help)
      sed -n '2,/^set -euo/p' "$0" | sed '$d'
      exit 0
      ;;
    -*)
      echo "real_art_measure.sh: unknown option $1" >&2
      exit 2
      ;;
    *)
      characters+=("$1")
      shift
      ;;
  esac
done
command -v jq > /dev/null || {
  echo "real_art_measure.sh: jq is missing (apt-get install jq)" >&2
  exit 1
}
[[ -x $cli ]] || {
  echo "real_art_measure.sh: no standee-cli at $cli (build the standee-cli target, or pass --cli)" >&2
  exit 1
}
if ((${#characters[@]} == 0)); then
  mapfile -t characters < <("$root/scripts/real_art.sh" list)
  if ((${#characters[@]} == 0)); then
    "$root/scripts/real_art.sh" convert > /dev/null
    mapfile -t characters < <("$root/scripts/real_art.sh" list)
  fi
fi
[[ -n $work ]] || work=$(mktemp -d /tmp/standee-real-art.XXXXXX)
mkdir -p "$work"

checkout=$(git -C "$(dirname "$cli")" log -1 --format='%h %cd' --date=iso 2>/dev/null || echo '?')
if [[ -n $(git -C "$(dirname "$cli")" status --porcelain --untracked-files=no 2>/dev/null) ]]; then
  checkout+=" + uncommitted changes"
fi
echo "standee-cli: $cli (checkout $checkout, binary of $(date -u -r "$cli" '+%F %T UTC')); work folder: $work"
echo "machine: $(nproc) cores, load average $(cut -d" " -f1-3 /proc/loadavg) (other builds slow the timings); build with the default thread count; no cache (fresh projects)"
reports=()
page_args=()
for dir in "${characters[@]}"; do
  name=$(basename "$dir")
  rm -rf "${work:?}/$name"
  mkdir -p "$work/$name"
  project=$work/$name/$name.json
  "$cli" import "$dir" -o "$project" > "$work/$name/import.log" 2>&1 || {
    echo "$name: import failed (see $work/$name/import.log)"
    continue
  }
  if ((propose)); then "$cli" propose-joints "$project" > "$work/$name/propose.log" 2>&1; fi
  "$cli" lambda "$project" > "$work/$name/lambda.log" 2>&1 || {
    echo "$name: lambda failed (see $work/$name/lambda.log)"
    continue
  }
  start=$(date +%s%N)
  "$cli" build "$project" --report "$work/$name/report.json" > "$work/$name/build.log" 2>&1 || true
  end=$(date +%s%N)
  [[ -f $work/$name/report.json ]] || {
    echo "$name: build wrote no report (see $work/$name/build.log)"
    continue
  }
  jq --arg name "$name" --argjson wall "$(((end - start) / 1000000))" \
    '{name: $name, commandMilliseconds: $wall} + .' "$work/$name/report.json" > "$work/$name/tagged.json"
  reports+=("$work/$name/tagged.json")
  page_args+=("$project")
  if [[ -d "$dir-truth" ]]; then page_args+=(--truth "$name=$dir-truth"); fi
done
((${#reports[@]})) || {
  echo "no character was measured"
  exit 1
}

# One row per character and a total; "present" = both views drawn (kind morph or cross-fade).
jq -r -s '
  # The rule of shortenedReason (core/authoring/.../real_art_report.h), which the page uses.
  def short: sub("^[^ ]+ \\(joint toward [^)]*\\): "; "") | sub("^[^ ]+/[a-z_]+: "; "")
             | gsub("[0-9]+(\\.[0-9]+)?"; "N") | gsub("[A-Za-z0-9_.-]+/[a-z_]+"; "PART/VIEW");
  def ms: (. * 10 | round) / 10;
  def rows: [.transitions[] | select(.kind != "fade")];
  def slowest(f): ([.[] | select(f)] | max_by(.milliseconds) // null);
  def where: if . == null then "-"
             else "\(.milliseconds | ms) ms (\(.part) \(.from)->\(.to), \(.morphVertices) morph vertices)" end;
  def line($title; $t; $wall; $cmd):
    ($t | length) as $n
    | ([$t[] | select(.kind == "morph")] | length) as $morphs
    | ([$t[] | select(.kind == "morph" and .certified and .flippedTriangles == 0
                      and .sampled.flipped == 0 and .flippedFrames == 0)] | length) as $good
    | "\($title): \($n) transitions between present views, \($morphs) morphs, \($good) certified with 0 flips"
      + " (\(if $n > 0 then ($good * 1000 / $n | round) / 10 else 0 end) %)"
      + (if $morphs > $good then ", \($morphs - $good) morphs kept with flips or uncertified" else "" end) + ";"
      + " build \($wall | ms) ms wall (\($cmd) ms with process start);"
      + " slowest \($t | slowest(true) | where); slowest morph \($t | slowest(.kind == "morph") | where);"
      + " slowest failing \($t | slowest(.kind != "morph") | where)";
  def histogram($t):
    [$t[] | select(.kind != "morph") | (.reason // "(no reason given)")
     | {short: short, first: ([scan("[0-9]+")] | if length > 0 then (.[0] | tonumber) else null end)}]
    | group_by(.short) | map({reason: .[0].short, n: length, firsts: [.[].first | select(. != null)]})
    | sort_by(-.n)
    | map("    \(.n) × \(.reason)"
          + if (.firsts | length) > 0 then " [first N: \(.firsts | min)-\(.firsts | max)]" else "" end)
    | .[];
  (.[] | line(.name; rows; .summary.wallMilliseconds; .commandMilliseconds), histogram(rows)),
  line("TOTAL (\(length) characters)"; [.[] | rows[]]; (map(.summary.wallMilliseconds) | add);
       (map(.commandMilliseconds) | add)),
  "  fallback reasons, all characters:",
  histogram([.[] | rows[]]),
  "  fades (a view absent): \([.[] | .transitions[] | select(.kind == "fade")] | length)"
' "${reports[@]}"
if [[ -n $page ]]; then
  echo "== $page"
  # The contact sheet of the direction convention, shown on the page (made from the converted art).
  if "$root/scripts/real_art.sh" contact "$(dirname "${characters[0]}")" > /dev/null; then
    mkdir -p "$(dirname "$page")"
    cp "$(dirname "${characters[0]}")/contact/directions.png" "${page%.md}_directions.png"
  fi
  "$cli" real-art "${page_args[@]}" -o "$page"
fi
