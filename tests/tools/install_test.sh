#!/bin/sh
# Issue 13.5: `cmake --install` into a temporary prefix gives a glint that renders from there and finds its
# OpenImageIO module and plot script relative to itself; `cpack -G DEB` gives a package whose dependencies are
# Debian's runtime packages (docs/install.md, "Installing").
# Usage: install_test.sh BUILD_DIR WORK
set -eu
build=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
status=0
fail() {
  echo "FAIL: $1"
  status=1
}

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
glint="$work/prefix/bin/glint"
[ -x "$glint" ] || fail "no executable at $glint"
[ -f "$work/prefix/share/man/man1/glint.1" ] || fail "no man page"
module=$(find "$work/prefix" -name libglint_oiio.so)
[ -n "$module" ] || fail "no OpenImageIO module under the prefix"
# A TIFF goes through the module: the one under the prefix, found relative to the executable.
"$glint" render -W 32 -H 24 -o "$work/out.png" -o "$work/out.tif" --json > "$work/render.json" ||
  fail "the installed glint does not render"
grep -q "\"openimageio_module\": \"$work/prefix/" "$work/render.json" ||
  fail "the module was not loaded from the prefix: $(grep openimageio_module "$work/render.json")"
[ -s "$work/out.png" ] && [ -s "$work/out.tif" ] || fail "no images"
if command -v groff > /dev/null 2>&1; then
  warnings=$(groff -man -Tutf8 -ww -z "$work/prefix/share/man/man1/glint.1" 2>&1)
  [ -z "$warnings" ] || fail "the man page has troff warnings: $warnings"
fi

if command -v dpkg-shlibdeps > /dev/null 2>&1; then
  (cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/package" > "$work/cpack.log" 2>&1) ||
    fail "cpack failed: $(tail -5 "$work/cpack.log")"
  deb=$(ls "$work/package"/*.deb 2> /dev/null | head -1)
  if [ -n "$deb" ]; then
    depends=$(dpkg-deb -f "$deb" Depends)
    for package in libegl-mesa0 libgl1-mesa-dri libpng16-16 libopenexr-3-1-30 libopenimageio2.4; do
      echo "$depends" | grep -q "$package" || fail "the .deb does not depend on $package: $depends"
    done
    contents=$(dpkg-deb -c "$deb")
    for file in ./usr/bin/glint ./usr/lib/glint/libglint_oiio.so ./usr/share/man/man1/glint.1; do
      echo "$contents" | grep -q " $file\$" || fail "the .deb lacks $file"
    done
    echo "package: $(basename "$deb"); Depends: $depends"
  else
    fail "cpack wrote no .deb"
  fi
else
  echo "note: dpkg-shlibdeps is missing (dpkg-dev): the .deb is not built here"
fi
[ $status -eq 0 ] && echo "installed, rendered from the prefix, packaged"
exit $status
