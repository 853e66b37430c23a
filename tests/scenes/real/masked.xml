<?xml version="1.0" encoding="utf-8"?>
<!-- Real-files corpus: cut-outs and see-through surfaces. A mask with a textured opacity over
     a two-sided diffuse panel, an emitting sphere with a null BSDF (light passes through its
     surface), a thin glass sheet, an OBJ of quads and an n-gon with a rough plastic, two
     instances of a shape group. -->
<scene version="3.0.0">
    <path value="common"/>
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <string name="fov_axis" value="smaller"/>
        <transform name="to_world">
            <lookat origin="0.4, 1.6, 4.4" target="0, 0.7, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="36"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.55"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="3" y="1.5"/>
            <translate y="1.5" z="-1.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.25, 0.2"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.8" y="0.6"/>
            <rotate y="1" angle="-20"/>
            <translate x="-0.4" y="0.7" z="0.2"/>
        </transform>
        <bsdf type="mask">
            <texture type="bitmap" name="opacity">
                <string name="filename" value="textures/opacity.png"/>
                <string name="filter_type" value="nearest"/>
            </texture>
            <bsdf type="twosided">
                <bsdf type="diffuse">
                    <rgb name="reflectance" value="0.2, 0.6, 0.3"/>
                </bsdf>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.9" y="1.5" z="-0.3"/>
        <float name="radius" value="0.25"/>
        <bsdf type="null"/>
        <emitter type="area">
            <rgb name="radiance" value="9, 8, 6"/>
        </emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.5" y="0.45"/>
            <rotate y="1" angle="35"/>
            <translate x="0.85" y="0.45" z="0.6"/>
        </transform>
        <bsdf type="thindielectric">
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="meshes/bowl.obj"/>
        <transform name="to_world">
            <scale value="0.55"/>
            <rotate x="1" angle="-90"/>
            <translate x="0.45" z="-0.6"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="roughplastic">
                <rgb name="diffuse_reflectance" value="0.3, 0.35, 0.8"/>
                <float name="alpha" value="0.15"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="shapegroup" id="pair">
        <shape type="cube">
            <transform name="to_world">
                <scale value="0.15"/>
                <translate y="0.15"/>
            </transform>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.8, 0.7, 0.2"/>
            </bsdf>
        </shape>
        <shape type="sphere">
            <point name="center" x="0" y="0.45" z="0"/>
            <float name="radius" value="0.15"/>
            <bsdf type="roughconductor">
                <string name="material" value="Au"/>
                <float name="alpha" value="0.2"/>
            </bsdf>
        </shape>
    </shape>
    <shape type="instance">
        <ref id="pair"/>
        <transform name="to_world">
            <translate x="-1.1" z="-0.5"/>
        </transform>
    </shape>
    <shape type="instance">
        <ref id="pair"/>
        <transform name="to_world">
            <rotate y="1" angle="40"/>
            <translate x="-1.3" z="0.5"/>
        </transform>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.25"/>
    </emitter>
</scene>
