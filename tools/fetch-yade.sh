#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — fetch YADE's source from Debian's archive, check it, unpack it.
#   fetch-yade.sh VERSION SHA256 DOWNLOAD_DIR UNPACK_DIR
# The mirror is read from this machine's apt sources (no host is hard-coded);
# a private apt state directory is used, so the system's sources are untouched.
set -euo pipefail
version=$1 sha=$2 dl=$3 dest=$4
tarball="$dl/yade_${version}.orig.tar.bz2"
mkdir -p "$dl"

have_good_tarball() { [ -f "$tarball" ] && echo "$sha  $tarball" | sha256sum -c --status; }

if ! have_good_tarball; then
  rm -f "$tarball"
  # the first Debian archive URI of the machine's sources (deb822 or one-line form)
  uri=$(grep -hE '^URIs:' /etc/apt/sources.list.d/*.sources 2>/dev/null | awk '{print $2}' \
          | grep -vE 'security|updates|backports' | grep -E '/debian/?$' | head -n1 || true)
  [ -n "$uri" ] || uri=$(grep -hE '^deb(-src)?\s' /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null \
          | grep -vE 'security|updates|backports' | awk '{for(i=2;i<=NF;i++) if ($i ~ /^(https?|file):/) {print $i; exit}}' \
          | grep -E '/debian/?$' | head -n1 || true)
  [ -n "$uri" ] || { echo "fetch-yade: no Debian archive URI found in /etc/apt/sources*" >&2; exit 1; }
  keyring=/usr/share/keyrings/debian-archive-keyring.gpg
  state="$dl/apt"; mkdir -p "$state/lists/partial" "$state/cache/archives/partial"
  found=""
  for suite in trixie forky sid; do     # Debian releases that carry yade $version
    printf 'Types: deb-src\nURIs: %s\nSuites: %s\nComponents: main\nSigned-By: %s\n' \
      "$uri" "$suite" "$keyring" > "$state/yade-src.sources"
    aptopts=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$state"
             -o Dir::State::Lists="$state/lists" -o Dir::Cache="$state/cache"
             -o Debug::NoLocking=1 -o APT::Sandbox::User=root)
    apt-get "${aptopts[@]}" -qq update >&2 || continue
    debver=$(apt-cache "${aptopts[@]}" showsrc yade 2>/dev/null | awk '/^Version:/{print $2}' | grep "^${version}-" | head -n1 || true)
    if [ -n "$debver" ]; then found=$suite; break; fi
  done
  [ -n "$found" ] || { echo "fetch-yade: yade ${version} source not found in $uri (trixie, forky, sid)" >&2; exit 1; }
  echo "fetch-yade: downloading yade ${version} source from $uri $found" >&2
  ( cd "$dl" && apt-get "${aptopts[@]}" -qq source --download-only --tar-only "yade=${debver}" >&2 )
  have_good_tarball || { echo "fetch-yade: sha256 of $tarball does not match the pinned $sha" >&2; exit 1; }
fi

# the project's patches to YADE (tools/patches/*.patch, each says why): a new patch set unpacks the
# source again (tar keeps the files' times, so only the patched files are rebuilt)
patches=$(ls "$(dirname "$0")"/patches/*.patch 2>/dev/null | sort || true)
pset=$(cat $patches /dev/null | sha1sum | cut -c1-12)
if [ ! -f "$dest/.vgcm-unpacked-$sha-$pset" ]; then
  rm -rf "$dest.tmp" && mkdir -p "$dest.tmp"
  tar -xjf "$tarball" -C "$dest.tmp" --strip-components=1
  for p in $patches; do
    echo "fetch-yade: applying $(basename "$p")" >&2
    patch -s -p1 -d "$dest.tmp" < "$p" >&2 || { echo "fetch-yade: $p does not apply to yade ${version}" >&2; exit 1; }
  done
  rm -rf "$dest" && mv "$dest.tmp" "$dest"
  touch "$dest/.vgcm-unpacked-$sha-$pset"
fi
echo "$dest"
