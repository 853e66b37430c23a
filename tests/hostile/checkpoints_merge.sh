# Class: checkpoints and merge. A checkpoint or a film whose parts disagree is refused with
# one line: a checksum catches accidents, and an edit with the checksum recomputed is caught
# where the header's counts, the integrator and the pixels must agree; films of two renders,
# of a Markov chain or of another program do not merge.
B="--scene cornell-box --res 32x32 --device cpu -q"
(cd "$T/in" &&
  "$RF" render $B --spp 4096 --batch 1024 --time 0.3 --checkpoint ck.ck -o img.exr >/dev/null 2>&1 &&
  "$RF" render $B --spp 4 --part 1/2 -o p1.exr >/dev/null 2>&1 && "$RF" render $B --spp 4 --part 2/2 -o p2.exr >/dev/null 2>&1 &&
  "$RF" render $B --spp 4 --part 1/2 -o p1b.exr >/dev/null 2>&1 &&
  "$RF" render --scene cornell-glass --res 32x32 --device cpu -q --spp 4 --part 2/2 -o glass2.exr >/dev/null 2>&1 &&
  "$RF" render $B --spp 4 --integrator mmlt -o chains.exr >/dev/null 2>&1 &&
  "$RF" render $B --spp 4 -o plain.png >/dev/null 2>&1 && "$RF" convert plain.png foreign.exr >/dev/null 2>&1)
# checkpoints edited with the checksum recomputed (checkpoint.cpp's layout)
python3 - "$T/in" <<'PY'
import struct, sys, zlib
d = sys.argv[1]
raw = open(d + "/ck.ck", "rb").read()
h = struct.unpack("<Q", raw[8:16])[0]
header, body = raw[16:16 + h].decode(), raw[16 + h:-16]
def put(name, header, body):
    f = b"RFCHKPT\n" + struct.pack("<Q", len(header)) + header.encode() + body
    f += struct.pack("<QI", len(f), zlib.crc32(f[8:]) & 0xFFFFFFFF) + b"END\n"
    open(d + "/" + name, "wb").write(f)
def edit(key, value):
    return "\n".join((key + " " + value) if line.startswith(key + " ") else line for line in header.split("\n"))
done = [l for l in header.split("\n") if l.startswith("done ")][0].split()[1]
put("same.ck", header, body)  # the control: rebuilt unchanged, it resumes
put("brighter.ck", edit("paths_camera", str(int(done) // 4)), body)
put("past.ck", edit("done", "99999999"), body)
put("other_integrator.ck", edit("id.integrator", "lt"), body)
neg = bytearray(body)
neg[0:4] = struct.pack("<f", -1.0)
put("negative.ck", header, bytes(neg))
bad = bytearray(raw)
bad[len(bad) // 2] ^= 0x40  # an accident: the checksum says so
open(d + "/flipped.ck", "wb").write(bytes(bad))
PY
snapshot

works "a checkpoint rebuilt unchanged resumes (the control)" render --resume same.ck --checkpoint "$T/out/a.ck" -o "$T/out/a.exr" -q
refused "a camera count edited, the checksum recomputed" "its film counts" render --resume brighter.ck --checkpoint "$T/out/b.ck" -o "$T/out/b.exr"
refused "samples done past the render's" "samples done of" render --resume past.ck --checkpoint "$T/out/c.ck" -o "$T/out/c.exr"
refused "the integrator edited" "its film counts" render --resume other_integrator.ck --checkpoint "$T/out/d.ck" -o "$T/out/d.exr"
refused "a negative pixel sum" "a pixel's sums are negative" render --resume negative.ck --checkpoint "$T/out/e.ck" -o "$T/out/e.exr"
refused "a flipped bit" "checksum" render --resume flipped.ck --checkpoint "$T/out/f.ck" -o "$T/out/f.exr"
refused "a checkpoint of another scene" "not a checkpoint of this render" render --scene cornell-glass --res 32x32 --device cpu -q --spp 4096 --batch 1024 --resume same.ck --checkpoint "$T/out/g.ck" -o "$T/out/g.exr"

refused "merge films of two scenes" "not renders of the same thing" merge p1.exr glass2.exr -o "$T/out/m.exr"
refused "merge a film twice" "given twice" merge p1.exr ./p1.exr -o "$T/out/m.exr"
refused "merge two films of the same samples" "hold the same samples" merge p1.exr p1b.exr -o "$T/out/m.exr"
refused "merge a Markov-chain render" "not a film rayfilm can merge" merge p1.exr chains.exr -o "$T/out/m.exr"
refused "merge another program's EXR" "not a film rayfilm can merge" merge p1.exr foreign.exr -o "$T/out/m.exr"
works "merge the two parts" merge p1.exr p2.exr -o "$T/out/m.exr" -q
