# Class: scene XML. What Mitsuba allows once is refused twice; every value that would make an
# image silently black or wrong (spectra, transforms, shapes of no area) is an error or a
# located warning; expansion of <default>s, substitution and tessellation are bounded in
# bytes and time; special files are refused. Large inputs come from generators, not files.

# xml FILE: the scene on stdin, a camera and a constant environment added inside <scene>.
xml() {
  { echo '<scene version="3.0.0">'
    echo '<emitter type="constant"/>'
    cat
    echo '</scene>'; } >"$T/in/$1"
}
cam='<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>'
cp "$SCENES/checker.png" "$SCENES/envlit.xml" "$SCENES/sky.exr" "$T/in/"
printf '400 0.5\n700 0.5\n' >"$T/in/ok.spd"
printf '500 0.5\n' >"$T/in/one.spd"
printf '400 -0.5\n700 0.5\n' >"$T/in/negative.spd"
printf '400 0.5abc\n700 0.5\n' >"$T/in/garbage.spd"
mkfifo "$T/in/fifo.spd" "$T/in/fifo.ply" "$T/in/fifo.png"
snapshot

# ---- what Mitsuba allows once
xml two_films.xml <<X
$cam<film type="hdrfilm"/><film type="hdrfilm"><integer name="width" value="8"/></film></sensor><shape type="rectangle"/>
X
refused "two <film>s in a sensor" "two_films.xml:3: <film type=\"hdrfilm\">: a second <film>" render two_films.xml $R --no-output
xml two_samplers.xml <<X
$cam<sampler type="independent"/><sampler type="independent"/></sensor><shape type="rectangle"/>
X
refused "two <sampler>s in a sensor" "a second <sampler>" render two_samplers.xml $R --no-output
xml two_filters.xml <<X
$cam<film type="hdrfilm"><rfilter type="box"/><rfilter type="tent"/></film></sensor><shape type="rectangle"/>
X
refused "two <rfilter>s in a film" "a second <rfilter>" render two_filters.xml $R --no-output
xml two_integrators.xml <<X
<integrator type="path"/><integrator type="ptracer"/>$cam</sensor><shape type="rectangle"/>
X
refused "two <integrator>s" "more than one <integrator>" render two_integrators.xml $R --no-output
xml two_envs.xml <<X
<emitter type="constant"/>$cam</sensor><shape type="rectangle"/>
X
refused "two environment emitters" "more than one environment emitter" render two_envs.xml $R --no-output

# ---- spectra, checked as <rgb> is
spectrum_case() {  # NAME TEXT PARAM-KIND VALUE
  xml "s_$1.xml" <<X
$cam</sensor><shape type="rectangle"><bsdf type="diffuse"><spectrum name="reflectance" $3="$4"/></bsdf></shape>
X
  refused "spectrum: $1" "$2" render "s_$1.xml" $R --no-output
}
spectrum_case one_pair "needs at least two" value "500:0.5"
spectrum_case negative "must not be negative" value "400:-0.5, 700:0.5"
spectrum_case overflow "beyond 1e30" value "400:1e300, 700:1e300"
spectrum_case past_double "is not a wavelength:value pair" value "400:1e999, 700:1"
spectrum_case garbage "is not a wavelength:value pair" value "400:0.5abc, 700:0.5"
spectrum_case nan "is not a wavelength:value pair" value "400:nan, 700:0.5"
spectrum_case decreasing "must increase" value "700:0.5, 400:0.5"
spectrum_case invisible "outside the visible range" value "0.4:0.5, 0.7:0.5"
spectrum_case constant_garbage "is not a spectrum" value "0.5abc"

spectrum_case file_one_line "needs at least two" filename "one.spd"
spectrum_case file_negative "must not be negative" filename "negative.spd"
spectrum_case file_garbage "expected 'wavelength value'" filename "garbage.spd"
spectrum_case file_fifo "is not a regular file" filename "fifo.spd"
xml s_emitter.xml <<X
$cam</sensor><shape type="rectangle"><emitter type="area"><spectrum name="radiance" value="1e39"/></emitter></shape>
X
refused "spectrum: an emission past float range" "beyond 1e30" render s_emitter.xml $R --no-output
xml f_bright.xml <<X
$cam</sensor><shape type="rectangle"><bsdf type="diffuse"><float name="reflectance" value="2"/></bsdf></shape>
X
warned "a <float> reflectance of 2 (Mitsuba takes it)" "f_bright.xml:3: <bsdf type=\"diffuse\">: reflectance 'reflectance' above 1 (2)" render f_bright.xml $R --no-output
xml s_ok.xml <<X
$cam</sensor><shape type="rectangle"><bsdf type="diffuse"><spectrum name="reflectance" filename="ok.spd"/></bsdf></shape>
X
works "spectrum: a good file" render s_ok.xml $R --no-output

# ---- transforms and shapes that lose geometry or light
xml spot_zero.xml <<X
$cam</sensor><shape type="rectangle"/><emitter type="spot"><transform name="to_world"><scale value="0"/></transform></emitter>
X
refused "a spot light scaled by 0" "gives the spot light no direction" render spot_zero.xml $R --no-output
xml projective.xml <<X
$cam</sensor><shape type="cube"><transform name="to_world"><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1"/></transform></shape>
X
refused "a projective shape matrix" "the last row must be 0 0 0 1" render projective.xml $R --no-output
xml huge_scale.xml <<X
$cam</sensor><shape type="cube"><transform name="to_world"><scale value="1e30"/><scale value="1e30"/></transform></shape>
X
refused "a transform past float range" "beyond float range" render huge_scale.xml $R --no-output
xml flat.xml <<X
$cam</sensor><shape type="rectangle"/><shape type="cube"><transform name="to_world"><scale value="0"/></transform></shape>
X
warned "a shape scaled by 0" "flat.xml:3: <shape type=\"cube\">: all 12 of its triangles have zero area" render flat.xml $R --no-output
if grep -q "its to_world is singular" "$T/stderr"; then ok; else bad "the zero-area warning does not name the singular transform"; fi

# ---- special files as assets
xml fifo_mesh.xml <<X
$cam</sensor><shape type="ply"><string name="filename" value="fifo.ply"/></shape>
X
refused "a FIFO as a mesh" "is not a regular file" render fifo_mesh.xml $R --no-output
xml fifo_tex.xml <<X
$cam</sensor><shape type="rectangle"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="fifo.png"/></texture></bsdf></shape>
X
refused "a FIFO as a texture" "not a regular file" render fifo_tex.xml $R --no-output

# ---- bounded expansion: generated inputs
python3 - "$T/in" <<'PY'
import sys
d = sys.argv[1]
cam = '<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="$w"/><integer name="height" value="$w"/></film></sensor>'
# ten defaults of ten copies each: 1.3 KB that expand to 10^10 bytes
s = ['<scene version="3.0.0">', '<default name="a0" value="xxxxxxxxxx"/>']
s += ['<default name="a%d" value="%s"/>' % (i, ("$a%d" % (i - 1)) * 10) for i in range(1, 11)]
s += ['<sensor type="perspective"><string name="x" value="$a10"/></sensor>', '</scene>']
open(d + "/bomb.xml", "w").write("\n".join(s))
# 100000 <default>s, each used: linear, not quadratic
s = ['<scene version="3.0.0">', '<default name="w" value="8"/>']
s += ['<default name="p%d" value="%d"/>' % (i, i % 7 + 1) for i in range(100000)]
s += [cam, '<emitter type="constant"/>']
s += ['<shape type="rectangle"><transform name="to_world"><scale value="$p%d"/></transform></shape>' % i for i in range(0, 100000, 50)]
s += ['</scene>']
open(d + "/many_defaults.xml", "w").write("\n".join(s))
# one attribute of 400000 substitutions
s = ['<scene version="3.0.0">'] + ['<default name="q%d" value="1"/>' % i for i in range(1000)]
s += ['<sensor type="perspective"><string name="s" value="%s"/></sensor>' % ("$q1 " * 400000), '</scene>']
open(d + "/long_attribute.xml", "w").write("\n".join(s))
# a chain of 100000 references (it overflowed the stack), textures past the memory, a spectrum
# file of 100000 samples used 100 times (its integration was quadratic)
s = ['<scene version="3.0.0">', '<sensor type="perspective"/>', '<bsdf type="diffuse" id="b0"/>']
s += ['<bsdf type="twosided" id="b%d"><ref id="b%d"/></bsdf>' % (i, i - 1) for i in range(1, 100000)]
s += ['<shape type="cube"><ref id="b99999"/></shape>', '</scene>']
open(d + "/ref_chain.xml", "w").write("\n".join(s))
s = ['<scene version="3.0.0">', '<sensor type="perspective"/>']
s += ['<shape type="rectangle"><bsdf type="diffuse"><texture type="bitmap" name="reflectance">'
      '<string name="filename" value="checker.png"/></texture></bsdf></shape>'] * 3000 + ['</scene>']
open(d + "/textures.xml", "w").write("\n".join(s))
open(d + "/long.spd", "w").write("".join("%.3f 0.5\n" % (380 + i * 0.004) for i in range(100000)))
s = ['<scene version="3.0.0">', cam, '<emitter type="constant"/>']
s += ['<shape type="rectangle"><bsdf type="diffuse"><spectrum name="reflectance" filename="long.spd"/></bsdf></shape>'] * 100
s += ['</scene>']
open(d + "/long_spectra.xml", "w").write("\n".join(s).replace("$w", "8"))
# spheres and instances: 300 KB of XML that would flatten to gigabytes of triangles
s = ['<scene version="3.0.0">', '<sensor type="perspective"/>', '<shape type="shapegroup" id="g">']
s += ['<shape type="sphere"/>'] * 100 + ['</shape>'] + ['<shape type="instance"><ref id="g"/></shape>'] * 6000 + ['</scene>']
open(d + "/instances.xml", "w").write("\n".join(s))
s = ['<scene version="3.0.0">', '<sensor type="perspective"/>'] + ['<shape type="sphere"/>'] * 8000 + ['</scene>']
open(d + "/spheres.xml", "w").write("\n".join(s))
PY
snapshot
LIMIT=20 refused "defaults that expand each other" "bomb.xml:9: substituting <default> values makes this attribute longer than 16 MiB" render bomb.xml $R --no-output
LIMIT=20 works "100000 defaults" render many_defaults.xml $R --no-output
LIMIT=20 refused "an attribute of 400000 substitutions" "unused parameter 's'" render long_attribute.xml $R --no-output
# within an address-space limit of 2 GB (a batch system's), the triangles are counted against it
LIMIT=20 ULIMIT_V=2000000 refused "instances past the memory" "triangles (instances and tessellated shapes count each copy) and 0 texels so far need" render instances.xml $R --no-output
LIMIT=20 ULIMIT_V=2000000 refused "spheres past the memory" "texels so far need" render spheres.xml $R --no-output
LIMIT=20 RAYFILM_HOST_MEMORY=256M refused "instances past RAYFILM_HOST_MEMORY" "more than the 256 MiB the host has for it" render instances.xml $R --no-output
LIMIT=60 RAYFILM_HOST_MEMORY=10M refused "textures past RAYFILM_HOST_MEMORY" "texels so far need" render textures.xml $R --no-output
LIMIT=20 refused "a chain of 100000 references" "ref_chain.xml:103: objects nested or referenced more than 100 deep" render ref_chain.xml $R --no-output
LIMIT=60 works "a spectrum file of 100000 samples, used 100 times" render long_spectra.xml $R --no-output
LIMIT=20 RAYFILM_HOST_MEMORY=lots refused "RAYFILM_HOST_MEMORY that is no size" "RAYFILM_HOST_MEMORY lots: expected a size" render envlit.xml $R --no-output

# A scene that emits nothing renders black: said before it renders, as Mitsuba does not.
xml dark.xml <<X
$cam</sensor><shape type="rectangle"/>
X
sed -i 's|<emitter type="constant"/>||' "$T/in/dark.xml"
warned "a scene without light" "dark.xml: nothing in the scene emits light" render dark.xml $R --no-output
