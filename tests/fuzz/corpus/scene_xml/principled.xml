<!-- Fuzz seed: the principled parity scene with procedural textures only. -->
<scene version="2.1.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="6"/></integrator>
    <sensor type="perspective" id="Camera">
        <string name="fov_axis" value="x"/>
        <float name="fov" value="42"/>
        <float name="near_clip" value="0.1"/>
        <float name="far_clip" value="100"/>
        <transform name="to_world"><lookat origin="0, 2.0, 4.4" target="0, 0.45, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <texture type="checkerboard" id="checker">
        <rgb name="color0" value="0.1 0.5 0.8"/>
        <transform name="to_uv"><scale x="3" y="3"/></transform>
    </texture>
    <bsdf type="twosided" id="mat-Floor">
        <bsdf type="principled">
            <rgb value="0.8 0.8 0.8" name="base_color"/>
            <float name="spec_tint" value="0.0"/>
            <float name="spec_trans" value="0.0"/>
            <texture type="checkerboard" name="metallic">
                <rgb name="color0" value="0.0"/>
                <rgb name="color1" value="0.8"/>
                <transform name="to_uv"><scale x="6" y="6"/></transform>
            </texture>
            <float name="anisotropic" value="0.0"/>
            <float name="roughness" value="0.5"/>
            <float name="sheen" value="0.0"/>
            <float name="sheen_tint" value="0.5"/>
            <float name="clearcoat" value="0.0"/>
            <float name="clearcoat_gloss" value="0.97"/>
            <float name="specular" value="0.5"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="mat-Metal">
        <bsdf type="principled">
            <rgb value="0.95 0.64 0.37" name="base_color"/>
            <float name="metallic" value="1.0"/>
            <float name="roughness" value="0.35"/>
            <texture type="checkerboard" name="anisotropic"/>
            <float name="specular" value="0.5"/>
        </bsdf>
    </bsdf>
    <bsdf type="principled" id="mat-Glass">
        <rgb value="0.9 0.95 1.0" name="base_color"/>
        <float name="spec_trans" value="1.0"/>
        <float name="roughness" value="0.15"/>
        <float name="eta" value="1.45"/>
    </bsdf>
    <bsdf type="twosided" id="mat-Coat">
        <bsdf type="principled">
            <rgb value="0.7 0.08 0.05" name="base_color"/>
            <texture type="checkerboard" name="roughness">
                <rgb name="color0" value="0.15"/>
                <rgb name="color1" value="0.9"/>
                <transform name="to_uv"><scale x="4" y="4"/></transform>
            </texture>
            <float name="sheen" value="0.8"/>
            <float name="sheen_tint" value="0.4"/>
            <float name="clearcoat" value="1.0"/>
            <float name="clearcoat_gloss" value="0.8"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="mat-Textured">
        <bsdf type="principled">
            <ref name="base_color" id="checker"/>
            <float name="roughness" value="0.3"/>
            <float name="spec_tint" value="0.7"/>
            <float name="specular" value="0.8"/>
            <float name="flatness" value="0.5"/>
            <float name="metallic" value="0.2"/>
        </bsdf>
    </bsdf>
    <emitter type="constant"><rgb name="radiance" value="0.15 0.17 0.2"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.7"/><rotate x="1" angle="90"/><translate x="0.6" y="3" z="1.0"/></transform>
        <emitter type="area"><rgb name="radiance" value="7"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="2.5"/><rotate x="1" angle="-90"/></transform>
        <ref id="mat-Floor" name="bsdf"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="2.5"/><translate y="2.5" z="-1.2"/></transform>
        <ref id="mat-Textured" name="bsdf"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.15" y="0.45" z="0"/>
        <float name="radius" value="0.45"/>
        <ref id="mat-Metal" name="bsdf"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.5" z="0.3"/>
        <float name="radius" value="0.5"/>
        <ref id="mat-Glass" name="bsdf"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.15" y="0.45" z="0"/>
        <float name="radius" value="0.45"/>
        <ref id="mat-Coat" name="bsdf"/>
    </shape>
</scene>
