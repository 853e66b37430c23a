# Class: meshes and images. Every number a mesh gives is a whole word, every index is checked
# (no wrap past 2^32, no face cut at 256 vertices), non-finite normals and uvs are refused in
# every format, a mesh of no area is not rendered black; images whose values are not colour
# (an alpha-only EXR, a PFM of scale 0) are refused; no reader waits on a FIFO.
python3 - "$T/in" <<'PY'
import math, struct, sys, zlib
d = sys.argv[1]
def w(name, text):
    open(d + "/" + name, "w").write(text)
tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
ring = "".join("v %.6f %.6f 0\n" % (math.cos(2 * math.pi * i / 300), math.sin(2 * math.pi * i / 300)) for i in range(300))
w("big_face.obj", ring + "f " + " ".join(str(i) for i in range(1, 301)) + "\n")
w("index_wrap.obj", tri + "f 1 2 4294967299\n")
w("two_dots.obj", "v 0 0 0\nv 1.5.5 0 0\nv 0 1 0\nf 1 2 3\n")
w("garbage.obj", "v 0 0 0\nv one 0 0\nv 0 1 0\nf 1 2 3\n")
w("two_corners.obj", tri + "f 1 2\n")
w("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n")
w("huge.obj", "v -3e38 0 0\nv 3e38 0 0\nv 0 3e38 0\nf 1 2 3\n")  # finite, but no edge between them is
w("huge.xml", '<scene version="3.0.0"><sensor type="perspective"/><emitter type="constant"/>'
  '<shape type="obj"><string name="filename" value="huge.obj"/></shape></scene>')
w("nan_normal.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
  "property float nx\nproperty float ny\nproperty float nz\nelement face 1\nproperty list uchar int vertex_indices\n"
  "end_header\n0 0 0 0 0 1\n1 0 0 nan 0 1\n0 1 0 0 0 1\n3 0 1 2\n")
# Mitsuba's .serialized, version 3, with texture coordinates, one of them NaN
def serialized(uvs):
    body = struct.pack("<I", 0x0002) + struct.pack("<QQ", 3, 1)
    body += struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<6f", *uvs) + struct.pack("<3I", 0, 1, 2)
    return struct.pack("<HH", 0x041C, 3) + zlib.compress(body)
open(d + "/nan_uv.serialized", "wb").write(serialized([0, 0, 1, 0, float("nan"), 1]))
open(d + "/good.serialized", "wb").write(serialized([0, 0, 1, 0, 0, 1]))
# PFM textures: scale 0 (read as black), a NaN scale, and a good one
def pfm(scale):
    return b"PF\n2 3\n" + scale + b"\n" + struct.pack("<18f", *([0.5] * 18))
for name, scale in (("zero", b"0"), ("nan", b"nan"), ("good", b"-1.0")):
    open(d + "/scale_%s.pfm" % name, "wb").write(pfm(scale))
# an image of two NaN values (an EXR or PFM keeps them; a PNG cannot)
vals = [0.5] * 18
vals[4] = vals[11] = float("nan")
open(d + "/nan_pixels.pfm", "wb").write(b"PF\n2 3\n-1.0\n" + struct.pack("<18f", *vals))
PY
for name in zero nan good; do
  cat >"$T/in/tex_$name.xml" <<X
<scene version="3.0.0"><sensor type="perspective"><transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform></sensor>
<emitter type="constant"/>
<shape type="rectangle"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="scale_$name.pfm"/></texture></bsdf></shape></scene>
X
done
for name in nan_uv good; do
  cat >"$T/in/ser_$name.xml" <<X
<scene version="3.0.0"><sensor type="perspective"><transform name="to_world"><lookat origin="0.3,0.3,4" target="0.3,0.3,0" up="0,1,0"/></transform></sensor>
<emitter type="constant"/>
<shape type="serialized"><string name="filename" value="$name.serialized"/></shape></scene>
X
done
mkfifo "$T/in/fifo.exr" "$T/in/fifo.obj"
(cd "$T/in" && "$RF" render --scene cornell-box $R -o a.exr >/dev/null 2>&1)
snapshot

works "an OBJ face of 300 vertices" render big_face.obj $R -o "$T/out/big.exr"
refused "an OBJ index past 2^32" "a face refers to vertex 4294967299 of 3" render index_wrap.obj $R --no-output
refused "an OBJ number '1.5.5'" "line 2: '1.5.5' is not a finite number" render two_dots.obj $R --no-output
refused "an OBJ coordinate 'one'" "line 2: 'one' is not a finite number" render garbage.obj $R --no-output
refused "an OBJ face of 2 vertices" "a face of 2 vertices" render two_corners.obj $R --no-output
refused "a mesh of no area, rendered as the scene" "all 2 of its triangles have zero area" render flat.obj $R --no-output
refused "a mesh past float's range, rendered as the scene" "its extent overflows float" render huge.obj $R --no-output
refused "a mesh past float's range, in a scene" "huge.xml:1: <shape type=\"obj\">: its extent overflows float" render huge.xml $R --no-output
refused "a PLY normal that is NaN" "the normal of vertex 1 is not finite" render nan_normal.ply $R --no-output
refused "a .serialized uv that is NaN" "the uv of vertex 2 is not finite" render ser_nan_uv.xml $R --no-output
works "a good .serialized" render ser_good.xml $R --no-output
refused "a PFM texture of scale 0" "a PFM whose scale is '0'" render tex_zero.xml $R --no-output
refused "a PFM texture of scale nan" "a PFM whose scale is 'nan'" render tex_nan.xml $R --no-output
works "a good PFM texture" render tex_good.xml $R --no-output
warned "converting NaN values to a PNG" "2 values of nan_pixels.pfm are not finite: black (white for +inf) in" convert nan_pixels.pfm "$T/out/n.png"
works "converting NaN values to an EXR (kept)" convert nan_pixels.pfm "$T/out/n.exr"
refused "a FIFO as the scene" "is not a regular file" render fifo.obj $R --no-output
refused "info on a FIFO" "is not a regular file" info fifo.exr
refused "diff against a FIFO" "is not a regular file" diff a.exr fifo.exr
refused "convert a FIFO" "is not a regular file" convert fifo.exr "$T/out/x.exr"
refused "merge a FIFO" "not a regular file" merge fifo.exr -o "$T/out/m.exr"
