<?xml version="1.0" encoding="utf-8"?>
<!-- Real-files corpus: a Radiance .hdr environment map (rotated) and a textured area emitter,
     rendered with Mitsuba's direct integrator (emitters seen directly and direct light). -->
<scene version="2.0.0">
    <path value="common"/>
    <default name="spp" value="64"/>
    <integrator type="direct">
        <integer name="emitter_samples" value="1"/>
        <integer name="bsdf_samples" value="1"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 1.0, 3.6" target="0, 0.6, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="envmap">
        <string name="filename" value="textures/sky.hdr"/>
        <float name="scale" value="0.8"/>
        <transform name="to_world">
            <rotate y="1" angle="60"/>
        </transform>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="2.5"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.6" y="0.4"/>
            <rotate y="1" angle="25"/>
            <translate x="-0.5" y="0.8" z="-0.4"/>
        </transform>
        <emitter type="area">
            <texture type="bitmap" name="radiance">
                <string name="filename" value="textures/glow.png"/>
            </texture>
        </emitter>
    </shape>
    <shape type="ply">
        <string name="filename" value="meshes/pillar.ply"/>
        <transform name="to_world">
            <scale x="0.6" y="0.6" z="0.9"/>
            <rotate x="1" angle="-90"/>
            <translate x="0.6" z="0.1"/>
        </transform>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.6, 0.5, 0.3"/>
        </bsdf>
    </shape>
</scene>
