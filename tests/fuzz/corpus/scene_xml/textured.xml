<!-- Parity scene: bitmap (8-bit sRGB PNG, bilinear and nearest, repeat and mirror wrapping,
     a uv transform) and checkerboard textures on diffuse and rough plastic surfaces. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 2.4, 3.6" target="0, 0.3, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <texture type="bitmap" id="floor_tex">
        <string name="filename" value="checker.png"/>
        <string name="wrap_mode" value="mirror"/>
        <transform name="to_uv"><scale x="2" y="2"/><translate x="0.1"/></transform>
    </texture>
    <shape type="rectangle">
        <transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><ref name="reflectance" id="floor_tex"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="90"/><translate y="3"/></transform>
        <emitter type="area"><rgb name="radiance" value="1.2"/></emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.7" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.9, 0.9, 0.2"/>
                <rgb name="color1" value="0.1, 0.2, 0.6"/>
                <transform name="to_uv"><scale x="6" y="4"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.4"/><rotate y="1" angle="35"/><translate x="0.7" y="0.4" z="0.1"/></transform>
        <bsdf type="roughplastic">
            <float name="alpha" value="0.3"/>
            <texture type="bitmap" name="diffuse_reflectance">
                <string name="filename" value="checker.png"/>
                <string name="filter_type" value="nearest"/>
            </texture>
        </bsdf>
    </shape>
</scene>
