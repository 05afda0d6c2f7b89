#!/usr/bin/env bash
# One command: install what is missing, build, and open the editor on the bundled sample.
#   ./scripts/run.sh [more editor arguments]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$root/build" -j2 --target standee standee-cli standee-viewer
exec "$root/build/app/standee" "$root/projects/mannequin/mannequin.json" "$@"
