#!/usr/bin/env bash
# ctest Install.InstalledProgramRendersAndOpensTheGui: installs the build tree into a temporary
# prefix and runs the installed merge-studio from a folder outside both trees: --version, a paper
# scenario rendered to PNG with OSMesa (byte-identical to the build tree's program), the GUI
# --offscreen --screenshot, and a clear error once the installed assets are broken.
# Usage: installed_program.sh BUILD_DIR PROJECT_VERSION
set -euo pipefail
build=$(cd "$1" && pwd)
version=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/merge-install-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
unset DISPLAY WAYLAND_DISPLAY MERGE_STUDIO_ASSETS

prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
ms=$prefix/bin/merge-studio
share=$prefix/share/merge-studio
for f in "$ms" "$share/assets/fonts.json" "$share/assets/theme.json" "$share/assets/icon.png" \
         "$share/scenarios/paper_scenario1.json" "$share/scenarios/paper_scenario2.json" \
         "$prefix/include/merge/dmdp.hpp" "$prefix/lib/libmerge_dmdp.a" \
         "$prefix/lib/libmerge_scenario.a" "$prefix/lib/libmerge_sim.a" \
         "$prefix/lib/cmake/MergeStudio/MergeStudioConfig.cmake"; do
  [ -e "$f" ] || fail "not installed: ${f#"$prefix"/}"
done
[ ! -e "$prefix/bin/assets" ] || fail "the installed bin/ must not hold the build tree's assets link"

got=$("$ms" --version)
[ "$got" = "merge-studio $version" ] || fail "--version printed '$got', want 'merge-studio $version'"

# PNG width and height from the IHDR chunk.
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{printf "%dx%d", $1*2^24+$2*2^16+$3*2^8+$4, $5*2^24+$6*2^16+$7*2^8+$8}'; }

mkdir "$work/run" && cd "$work/run"
scenario=$share/scenarios/paper_scenario1.json
"$ms" render "$scenario" --out installed --figures position --size 800x450 > render.log 2>&1 ||
  { cat render.log; fail "the installed program could not render"; }
"$build/merge-studio" render "$scenario" --out built --figures position --size 800x450 \
  > built.log 2>&1 || { cat built.log; fail "the build tree's program could not render"; }
png=installed/paper_scenario1_position.png
[ "$(png_size "$png")" = 800x450 ] || fail "$png is $(png_size "$png"), want 800x450"
cmp -s "$png" built/paper_scenario1_position.png ||
  fail "the installed program's figure differs from the build tree's (different assets?)"

"$ms" --offscreen --state-dir state --size 800x450 --screenshot gui.png "$scenario" > gui.log 2>&1 ||
  { cat gui.log; fail "the installed GUI could not run offscreen"; }
[ "$(png_size gui.png)" = 800x450 ] || fail "gui.png is $(png_size gui.png), want 800x450"

# Without its installed theme the program must say where it looked, not fall back silently.
rm "$share/assets/theme.json"
if "$ms" render "$scenario" --out broken --figures position > broken.log 2>&1; then
  fail "render succeeded without share/merge-studio/assets/theme.json"
fi
grep -q "share/merge-studio/assets lacks theme.json" broken.log ||
  { cat broken.log; fail "the error does not name the missing asset"; }
echo "installed program: --version, render, offscreen GUI and the missing-asset error all correct"
