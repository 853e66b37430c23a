# Class: the command line and its outputs. No output may replace a file the command reads
# (the scene, an include, a mesh, a texture, an environment map, a spectrum, a checkpoint
# resumed from, an image compared or converted, a film merged) or another output, however it
# is spelt (relative, absolute, through a symbolic or a hard link); a resumed copy of a
# checkpoint goes on in the copy; numbers that cannot mean anything are refused.
cp "$SCENES/envlit.xml" "$SCENES/sky.exr" "$SCENES/textured.xml" "$SCENES/checker.png" "$T/in/"
mkdir -p "$T/in/sub"
printf '<scene version="3.0.0">\n<include filename="sub/part.xml"/>\n</scene>\n' >"$T/in/inc.xml"
grep -v '<default' "$T/in/envlit.xml" | sed -e 's|\$spp|1|; s|\$res|16|' >"$T/in/sub/body.xml"
printf '<scene version="3.0.0">\n<include filename="body.xml"/>\n</scene>\n' >"$T/in/sub/part.xml"
printf '400 0.5\n700 0.5\n' >"$T/in/grey.spd"
scene spd.xml '<shape type="rectangle"><bsdf type="diffuse"><spectrum name="reflectance" filename="grey.spd"/></bsdf></shape>'
ln -s sky.exr "$T/in/sky-link.exr"
ln "$T/in/sky.exr" "$T/in/sky-hard.exr"
(cd "$T/in" && "$RF" render envlit.xml $R -o a.exr >/dev/null 2>&1 && "$RF" render envlit.xml $R --seed 1 -o b.exr >/dev/null 2>&1 &&
  "$RF" render envlit.xml $R --part 1/2 -o p1.exr >/dev/null 2>&1 && "$RF" render envlit.xml $R --part 2/2 -o p2.exr >/dev/null 2>&1)
snapshot

refused "--checkpoint names the scene file" "the scene file" render envlit.xml $R --checkpoint envlit.xml
refused "-o names the environment map" "envlit.xml:18, an environment map" render envlit.xml $R -o sky.exr
refused "-o names it through ../" "an environment map" render envlit.xml $R -o sub/../sky.exr
refused "-o names it by its absolute path" "an environment map" render envlit.xml $R -o "$T/in/sky.exr"
refused "-o names it through a symbolic link" "an environment map" render envlit.xml $R -o sky-link.exr
refused "-o names it through a hard link" "an environment map" render envlit.xml $R -o sky-hard.exr
refused "--png names the texture" "textured.xml:17, a texture" render textured.xml $R --png checker.png -o "$T/out/t.exr"
refused "-o names the map of an included file" "an environment map" render inc.xml $R -o sky.exr
refused "--checkpoint names an included file" "an include" render inc.xml $R --checkpoint sub/body.xml -o "$T/out/x.exr"
refused "--checkpoint names a spectrum file" "a spectrum" render spd.xml $R --checkpoint grey.spd -o "$T/out/x.exr"
refused "--checkpoint is -o" "the same file as -o" render envlit.xml $R -o "$T/out/x.exr" --checkpoint "$T/out/x.exr"
refused "--checkpoint is --png through ./" "the same file as --png" render envlit.xml $R -o "$T/out/x.exr" --png "$T/out/x.png" --checkpoint "$T/out/./x.png"
refused "diff --error-image names the image" "the IMAGE" diff a.exr b.exr --error-image a.exr
refused "diff --error-image names the reference" "the REFERENCE" diff a.exr b.exr --error-image ./b.exr
refused "convert onto its input" "the INPUT" convert a.exr a.exr
refused "merge -o names a film merged" "a film to merge" merge p1.exr p2.exr -o p2.exr
refused "merge --png and -o the same" "the same file as -o" merge p1.exr p2.exr -o "$T/out/m.png" --png "$T/out/m.png"
refused "diff --fail-above -1 (a relative MSE is never negative)" "at least 0" diff a.exr b.exr --fail-above -1
refused "diff --error-scale 0" "more than 0" diff a.exr b.exr --error-scale 0 --error-image "$T/out/e.png"
refused "diff --error-scale -1" "more than 0" diff a.exr b.exr --error-scale -1 --error-image "$T/out/e.png"
refused "bench film --threads past the bound" "from 0 to 4096" bench film --threads 100000
refused "render --threads past the bound" "from 0 to 4096" render envlit.xml $R --threads 5000 -o "$T/out/x.exr"
refused "--time nan" "duration" render envlit.xml $R --time nan -o "$T/out/x.exr"

# A budget shorter than one batch still writes the image of that batch.
rm -f "$T/in/tiny.exr"
works "--time 1e-300" render --scene cornell-box --res 32x32 --spp 4096 -q --time 1e-300 -o "$T/out/tiny.exr"
if [ -s "$T/out/tiny.exr" ] && "$RF" info "$T/out/tiny.exr" | grep -q "rayfilm:stopped"; then ok; else bad "--time 1e-300: no image of the first batch"; fi

# A checkpoint copied and resumed goes on in the copy; the original is left as it was.
rm -rf "$T/ck" && mkdir -p "$T/ck"
"$RF" render --scene cornell-box --res 64x64 --spp 4096 --batch 4096 --device cpu --time 0.5 -q -o "$T/ck/img.exr" \
  --checkpoint "$T/ck/orig.ck" >/dev/null 2>&1
cp "$T/ck/orig.ck" "$T/ck/backup.ck"
before=$(md5sum <"$T/ck/orig.ck")
timeout "$LIMIT" "$RF" render --resume "$T/ck/backup.ck" --time 0.5 -q >/dev/null 2>"$T/stderr"
if [ "$(md5sum <"$T/ck/orig.ck")" = "$before" ] && [ "$(md5sum <"$T/ck/backup.ck")" != "$before" ]; then ok; else
  bad "resuming a copy: the original changed or the copy did not: $(cat "$T/stderr")"
fi
# --checkpoint given again goes there instead.
timeout "$LIMIT" "$RF" render --resume "$T/ck/backup.ck" --checkpoint "$T/ck/third.ck" --time 0.5 -q >/dev/null 2>&1
if [ -s "$T/ck/third.ck" ]; then ok; else bad "--resume with --checkpoint: no checkpoint in the file named"; fi

# Errors that name the actual cause (each once named another, or none).
refused "-o with nothing before .exr" "the file name is only an extension" render envlit.xml $R -o "$T/out/.exr"
refused "--film-memory 0" "the size must be at least 1 byte" render envlit.xml $R --film-memory 0 -o "$T/out/x.exr"
refused "--film-dir that does not exist" "--film-dir $T/nowhere: no such directory" render envlit.xml $R --film-dir "$T/nowhere" -o "$T/out/x.exr"
refused "--resume of a file that is no checkpoint" "checkpoint envlit.xml: is not a rayfilm checkpoint" render envlit.xml $R --resume envlit.xml -o "$T/out/x.exr"
refused "info on a scene file" "image envlit.xml: not an image rayfilm reads" info envlit.xml
if ! grep -q "envlit.xml: image envlit.xml" "$T/stderr"; then ok; else bad "info names the file twice: $(cat "$T/stderr")"; fi
refused "--device with a space in its list" "--device" render envlit.xml $R --device "cpu, 99" -o "$T/out/x.exr"
if grep -q -- "--device 99:" "$T/stderr"; then ok; else bad "a list's item not trimmed: $(cat "$T/stderr")"; fi
refused "--exposure 1e300 (every pixel white)" "at most 64 either way" render envlit.xml $R --exposure 1e300 --png "$T/out/x.png" -o "$T/out/x.exr"
refused "convert --exposure -100" "at most 64 either way" convert a.exr "$T/out/x.png" --exposure -100
