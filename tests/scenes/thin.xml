<!-- Parity scene for principledthin, in the style of the other exporter-style scenes (version
     2.1.0 header, space-separated rgb values, materials by id): a translucent curtain (diffuse
     transmission, some specular transmission, sheen), a frosted tinted pane (mostly specular
     transmission, anisotropic) whose diffuse transmission is a checkerboard, and a leaf-green
     sheet seen edge-on, in front of a lit diffuse sphere and a back wall, under an area light
     behind the sheets and a dim sky. -->
<scene version="2.1.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="6"/></integrator>
    <sensor type="perspective" id="Camera">
        <string name="fov_axis" value="x"/>
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0.2, 1.6, 4.4" target="0, 0.6, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="principledthin" id="mat-Curtain">
        <rgb value="0.85 0.75 0.6" name="base_color"/>
        <float name="roughness" value="0.6"/>
        <float name="diff_trans" value="1.2"/>
        <float name="spec_trans" value="0.3"/>
        <float name="sheen" value="0.5"/>
        <float name="sheen_tint" value="0.5"/>
        <float name="eta" value="1.4"/>
    </bsdf>
    <bsdf type="principledthin" id="mat-Pane">
        <rgb value="0.7 0.85 0.95" name="base_color"/>
        <float name="roughness" value="0.3"/>
        <float name="anisotropic" value="0.5"/>
        <float name="spec_trans" value="0.8"/>
        <float name="spec_tint" value="0.4"/>
        <texture type="checkerboard" name="diff_trans">
            <rgb name="color0" value="0.2"/>
            <rgb name="color1" value="0.8"/>
            <transform name="to_uv"><scale x="3" y="3"/></transform>
        </texture>
        <float name="eta" value="1.5"/>
    </bsdf>
    <bsdf type="principledthin" id="mat-Leaf">
        <rgb value="0.25 0.6 0.15" name="base_color"/>
        <float name="roughness" value="0.45"/>
        <float name="diff_trans" value="0.8"/>
        <float name="flatness" value="0.5"/>
    </bsdf>
    <bsdf type="twosided" id="mat-White">
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7 0.7 0.7"/></bsdf>
    </bsdf>
    <bsdf type="twosided" id="mat-Red">
        <bsdf type="diffuse"><rgb name="reflectance" value="0.75 0.2 0.15"/></bsdf>
    </bsdf>
    <emitter type="constant"><rgb name="radiance" value="0.12 0.14 0.17"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="60"/><translate x="0" y="2.6" z="-1.4"/></transform>
        <emitter type="area"><rgb name="radiance" value="9"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="2.5"/><rotate x="1" angle="-90"/></transform>
        <ref id="mat-White" name="bsdf"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="2.5"/><translate y="2.5" z="-2.2"/></transform>
        <ref id="mat-White" name="bsdf"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.1" y="0.45" z="-0.9"/>
        <float name="radius" value="0.45"/>
        <ref id="mat-Red" name="bsdf"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.55" y="0.6"/><rotate y="1" angle="15"/><translate x="-0.75" y="0.6" z="0.1"/></transform>
        <ref id="mat-Curtain" name="bsdf"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.55" y="0.6"/><rotate y="1" angle="-20"/><translate x="0.75" y="0.6" z="0.1"/></transform>
        <ref id="mat-Pane" name="bsdf"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.5" y="0.35"/><rotate y="1" angle="80"/><translate x="0.05" y="0.35" z="0.7"/></transform>
        <ref id="mat-Leaf" name="bsdf"/>
    </shape>
</scene>
