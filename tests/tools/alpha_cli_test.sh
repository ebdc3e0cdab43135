#!/usr/bin/env bash
# One alpha convention through the pipeline (docs/cli.md, "Alpha"): the framebuffer is premultiplied, EXR stores it so,
# PNG and TIFF store straight colour, and every reader premultiplies again. Checked against OpenImageIO's oiiotool
# (its reader, its --over compositing and its own straight PNG made from glint's EXR), never against glint's
# own writer alone. Usage: alpha_cli_test.sh GLINT FIXTURES_DIR WORK_DIR
set -eu
glint=$1 fixtures=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cd "$work"
command -v oiiotool >/dev/null || { echo "SKIP: oiiotool is not installed"; exit 77; }
fail() { echo "alpha_cli_test: $*" >&2; exit 1; }

# One pixel's channels as oiiotool reads them: "R G B A" in [0, 1] with six decimals. With `straight`, the
# file's own samples (oiio:UnassociatedAlpha); without, OpenImageIO's premultiplied reading of them.
pixel() {
  local file=$1 x=$2 y=$3 mode=${4:-}
  local config=()
  [[ $mode == straight ]] && config=(--iconfig oiio:UnassociatedAlpha 1)
  oiiotool "${config[@]}" "$file" --cut "1x1+$x+$y" --printstats | sed -n 's/^ *Stats Min: \(.*\) (float)$/\1/p'
}
expect_pixel() {
  local what=$1 expected=$2 got
  got=$(pixel "${@:3}")
  [[ $got == "$expected" ]] || fail "$what: ($got), expected ($expected)"
}

quad=$fixtures/alpha_blend_emissive.gltf  # emission (1, 0.5, 0.25) at alpha 0.5 over the middle of the view
# Undithered, so that every pixel of the quad holds the same codes.
"$glint" render "$quad" --transparent --msaa 1 -W 16 -H 16 --dither off -o b.exr -o b.png -o b.tif

# EXR: associated alpha, the premultiplied colour as it is.
expect_pixel "EXR inside the quad" "0.500000 0.250000 0.125000 0.500000" b.exr 8 8
expect_pixel "EXR outside the quad" "0.000000 0.000000 0.000000 0.000000" b.exr 0 0
# PNG and TIFF: straight colour, codes (255, 188, 137, 128) = sRGB of (1, 0.5, 0.25) and alpha 0.5.
for file in b.png b.tif; do
  expect_pixel "$file inside the quad (straight samples)" "1.000000 0.737255 0.537255 0.501961" "$file" 8 8 straight
  expect_pixel "$file outside the quad (straight samples)" "0.000000 0.000000 0.000000 0.000000" "$file" 0 0 straight
done

# A straight-alpha PNG that OpenImageIO makes from glint's EXR is the PNG glint wrote, and glint's reader agrees
# that PNG, TIFF and EXR hold the same picture.
# (OpenImageIO 2.4's --colorconvert works on the values as they are, so it is told to un-premultiply first, and that
# the result is straight so that its PNG writer does not divide again.)
oiiotool b.exr --unpremult --colorconvert linear sRGB --attrib oiio:UnassociatedAlpha 1 -d uint8 -o oiio-from-exr.png
"$glint" compare b.png oiio-from-exr.png --fail 0 --failpercent 0 || fail "glint's PNG differs from oiiotool's"
"$glint" compare b.tif b.png --fail 0 --failpercent 0 || fail "glint's TIFF differs from its PNG"
"$glint" compare b.exr b.png || fail "glint's EXR and PNG differ beyond the default thresholds"

# Compositing the premultiplied EXR over white (oiiotool --over) is the render over a white background, also at the
# anti-aliased edges of 4x MSAA, where a straight-alpha mix-up darkens the silhouette. At 18 pixels the quad's
# edges cross the middle of pixels 4 and 13.
for msaa in 1 4; do
  "$glint" render "$quad" --transparent --msaa $msaa -W 18 -H 18 --exr-type float --dither off \
    -o "t$msaa.exr" -o "t$msaa.png"
  "$glint" render "$quad" --background 1,1,1 --msaa $msaa -W 18 -H 18 --exr-type float -o "w$msaa.exr"
  oiiotool --pattern constant:color=1,1,1,1 18x18 4 -d float -o white.exr
  oiiotool "t$msaa.exr" white.exr --over -d float -o "over$msaa.exr"
  "$glint" compare "over$msaa.exr" "w$msaa.exr" --fail 1e-6 --failpercent 0 ||
    fail "the EXR over white (msaa $msaa) is not the render over white"
done
# The PNG's edge pixels hold the quad's own straight colour at partial alpha: no dark fringe. Pixel (4, 4) is a
# corner of the quad, a quarter covered.
edge=$(pixel t4.png 4 4 straight)
read -r r g b a <<<"$edge"
[[ $r == 1.000000 && $g == 0.737255 && $b == 0.537255 ]] || fail "the anti-aliased edge is ($edge), not straight (1, 0.737, 0.537)"
[[ $a != 0.000000 && $a != 0.501961 ]] || fail "pixel (4, 4) is not an edge pixel at 4x MSAA: alpha $a"

# The clear colour is the straight --background premultiplied: EXR (0.25, 0.125, 0.05, 0.5), PNG straight codes
# (188, 137, 89, 128).
"$glint" render "$quad" --background 0.5,0.25,0.1,0.5 --msaa 1 -W 16 -H 16 --exr-type float \
  --dither off -o bg.exr -o bg.png
expect_pixel "EXR background" "0.250000 0.125000 0.050000 0.500000" bg.exr 0 0
expect_pixel "PNG background (straight samples)" "0.737255 0.537255 0.349020 0.501961" bg.png 0 0 straight
echo "alpha_cli_test: all checks passed"
