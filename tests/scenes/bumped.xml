<!-- Parity scene for bump and normal maps, in the style of Mitsuba's Blender exporter (version
     2.1.0 header, space-separated rgb values, materials by id, twosided outside the map, the
     map's texture by the exporter's name bumpmap_tex): a bump-mapped principled floor, a
     normal-mapped principled back wall, a bump-mapped rough metal cube (one-sided), a
     normal-mapped cube inside which twosided sits under the map, and a rough glass slab with
     a normal map, under a square area light and a dim sky. Heights and normals are 8-bit
     images read raw (scripts/make_test_images.py). -->
<scene version="2.1.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="6"/></integrator>
    <sensor type="perspective" id="Camera">
        <string name="fov_axis" value="x"/>
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0.3, 2.2, 4.3" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="twosided" id="mat-Floor">
        <bsdf type="bumpmap">
            <texture type="bitmap" name="bumpmap_tex">
                <string name="filename" value="bumps.png"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv"><scale x="3" y="3"/></transform>
            </texture>
            <float name="scale" value="0.12"/>
            <bsdf type="principled">
                <rgb value="0.75 0.7 0.6" name="base_color"/>
                <float name="roughness" value="0.35"/>
                <float name="metallic" value="0.0"/>
                <float name="specular" value="0.5"/>
                <float name="clearcoat" value="0.3"/>
            </bsdf>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="mat-Wall">
        <bsdf type="normalmap">
            <texture type="bitmap" name="normalmap">
                <string name="filename" value="normals.png"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv"><scale x="2" y="2"/></transform>
            </texture>
            <bsdf type="principled">
                <rgb value="0.3 0.45 0.7" name="base_color"/>
                <float name="roughness" value="0.25"/>
                <float name="metallic" value="0.4"/>
                <float name="anisotropic" value="0.5"/>
            </bsdf>
        </bsdf>
    </bsdf>
    <bsdf type="bumpmap" id="mat-Metal">
        <texture type="bitmap" name="bumpmap_tex">
            <string name="filename" value="bumps.png"/>
            <boolean name="raw" value="true"/>
        </texture>
        <float name="scale" value="0.08"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </bsdf>
    <bsdf type="normalmap" id="mat-Tiles">
        <texture type="bitmap" name="normalmap">
            <string name="filename" value="normals.png"/>
            <boolean name="raw" value="true"/>
        </texture>
        <bsdf type="twosided">
            <bsdf type="diffuse"><rgb name="reflectance" value="0.7 0.25 0.2"/></bsdf>
        </bsdf>
    </bsdf>
    <bsdf type="normalmap" id="mat-Glass">
        <texture type="bitmap" name="normalmap">
            <string name="filename" value="normals.png"/>
            <boolean name="raw" value="true"/>
        </texture>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.1"/>
            <float name="int_ior" value="1.5"/>
        </bsdf>
    </bsdf>
    <emitter type="constant"><rgb name="radiance" value="0.15 0.17 0.2"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.7"/><rotate x="1" angle="90"/><translate x="0.5" y="3" z="0.8"/></transform>
        <emitter type="area"><rgb name="radiance" value="8"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="2.5"/><rotate x="1" angle="-90"/></transform>
        <ref id="mat-Floor" name="bsdf"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="2.5"/><translate y="2.5" z="-1.2"/></transform>
        <ref id="mat-Wall" name="bsdf"/>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.4"/><rotate y="1" angle="30"/><translate x="-1.1" y="0.4" z="0"/></transform>
        <ref id="mat-Metal" name="bsdf"/>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.4"/><rotate y="1" angle="-20"/><translate x="1.1" y="0.4" z="0"/></transform>
        <ref id="mat-Tiles" name="bsdf"/>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale x="0.45" y="0.35" z="0.06"/><rotate y="1" angle="10"/><translate x="0" y="0.36" z="0.6"/></transform>
        <ref id="mat-Glass" name="bsdf"/>
    </shape>
</scene>
