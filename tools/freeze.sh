#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — a frozen copy of the code for a long campaign, so that editing or rebuilding the tree
# does not change the jobs of a campaign under way (docs/campaigns.md, "Frozen copies").
#   tools/freeze.sh NAME        ->  ~/.cache/vgcm/frozen/NAME/{src,prefix,yade,VERSION,PHYSICS}
# src: the committed tree (HEAD); prefix: a copy of build/prefix with HEAD's py/vgcm in it and every path
# pointed at the copy (refused when pkg/ differs from HEAD: the plugin was built from the working tree);
# yade: the launcher to run the campaign with (and VGCM_YADE for its jobs):
#   cd ~/.cache/vgcm/frozen/NAME/src && VGCM_YADE=../yade ../yade -n -x scripts/campaign.py TABLE ...
set -euo pipefail
name=${1:?usage: tools/freeze.sh NAME}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${VGCM_BUILD_DIR:-$root/build}
dest=${VGCM_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/vgcm}/frozen/$name
if [ -n "$(git -C "$root" status --porcelain -- pkg cmake)" ]; then
  echo "freeze: pkg/ or cmake/ have uncommitted changes; commit them and rebuild first" >&2
  exit 1
fi
"$root/tools/setup.sh" >/dev/null             # the plugin built from the committed pkg/
rm -rf "$dest" && mkdir -p "$dest/src"
git -C "$root" archive HEAD | tar -x -C "$dest/src"
cp -a "$build/prefix" "$dest/prefix"
launcher=$(ls "$dest"/prefix/bin/yade* | grep -E '/yade(-[0-9.]+)?$' | head -n1)
# every text file that names the build's prefix (the launcher, yade-batch, yade/config.py) names the copy
find "$dest/prefix" -name __pycache__ -type d -prune -exec rm -rf {} +
grep -rlI "$build/prefix" "$dest/prefix" | xargs -r sed -i "s#$build/prefix#$dest/prefix#g"
if grep -rqI "$build/prefix" "$dest/prefix"; then echo "freeze: $dest/prefix still names $build/prefix" >&2; exit 1; fi
lib=$(find "$dest/prefix/lib" -maxdepth 2 -type d -name "yade*" | head -n1)
rm -rf "$lib/py/vgcm" && cp -r "$dest/src/py/vgcm" "$lib/py/vgcm"      # HEAD's package, whatever the tree holds
printf '#!/bin/sh\n# vgcm frozen copy %s\n: "${OMP_WAIT_POLICY:=passive}"\nexport OMP_WAIT_POLICY\nexport YADE_PREFIX="%s"\nexport LD_LIBRARY_PATH="%s${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"\nexec "%s" "$@"\n' \
  "$name" "$dest/prefix" "$lib" "$launcher" > "$dest/yade"
chmod +x "$dest/yade"
git -C "$root" describe --always --dirty > "$dest/VERSION"
"$root/tools/physics-id.sh" "$dest/src" > "$dest/PHYSICS"
echo "freeze: $dest ($(cat "$dest/VERSION"), physics $(cat "$dest/PHYSICS")); run from $dest/src with VGCM_YADE=$dest/yade"
echo "freeze: a page of these runs says: Runs: code $(cat "$dest/VERSION"), physics $(cat "$dest/PHYSICS")."
