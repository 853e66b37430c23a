<!-- Parity scene for blendbsdf, in the style of Mitsuba's Blender exporter (version 2.1.0
     header, space-separated rgb values, materials by id, the blend's two BSDFs named bsdf1
     and bsdf2, each inside twosided): a floor blending a principled BSDF with rough copper, a
     back wall whose blend weight is a checkerboard (Mitsuba's textured weight), a cube
     blending two plastics under a bump map, a sphere blending diffuse with a null BSDF (a
     see-through surface), and two panels of one twosided material with two BSDFs (diffuse in
     front, gold behind), one showing the camera its front and one its back, under a square
     area light and a dim sky. -->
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
    <bsdf type="blendbsdf" id="mat-Floor">
        <float name="weight" value="0.35"/>
        <bsdf type="twosided" name="bsdf1">
            <bsdf type="principled">
                <rgb value="0.75 0.7 0.6" name="base_color"/>
                <float name="roughness" value="0.5"/>
                <float name="specular" value="0.5"/>
            </bsdf>
        </bsdf>
        <bsdf type="twosided" name="bsdf2">
            <bsdf type="roughconductor">
                <string name="material" value="Cu"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.12"/>
            </bsdf>
        </bsdf>
    </bsdf>
    <bsdf type="blendbsdf" id="mat-Wall">
        <texture type="checkerboard" name="weight">
            <rgb name="color0" value="0.1"/>
            <rgb name="color1" value="0.9"/>
            <transform name="to_uv"><scale x="4" y="4"/></transform>
        </texture>
        <bsdf type="twosided" name="bsdf1">
            <bsdf type="diffuse"><rgb name="reflectance" value="0.25 0.4 0.7"/></bsdf>
        </bsdf>
        <bsdf type="twosided" name="bsdf2">
            <bsdf type="roughconductor">
                <string name="material" value="Al"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.3"/>
            </bsdf>
        </bsdf>
    </bsdf>
    <bsdf type="bumpmap" id="mat-Box">
        <texture type="bitmap" name="bumpmap_tex">
            <string name="filename" value="bumps.png"/>
            <boolean name="raw" value="true"/>
        </texture>
        <float name="scale" value="0.08"/>
        <bsdf type="blendbsdf">
            <float name="weight" value="0.6"/>
            <bsdf type="twosided" name="bsdf1">
                <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.7 0.25 0.2"/></bsdf>
            </bsdf>
            <bsdf type="twosided" name="bsdf2">
                <bsdf type="roughplastic">
                    <rgb name="diffuse_reflectance" value="0.2 0.6 0.3"/>
                    <float name="alpha" value="0.2"/>
                </bsdf>
            </bsdf>
        </bsdf>
    </bsdf>
    <bsdf type="blendbsdf" id="mat-Veil">
        <float name="weight" value="0.5"/>
        <bsdf type="null" name="bsdf1"/>
        <bsdf type="twosided" name="bsdf2">
            <bsdf type="diffuse"><rgb name="reflectance" value="0.8 0.75 0.3"/></bsdf>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="mat-Panel">
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8 0.5 0.2"/></bsdf>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.25"/>
        </bsdf>
    </bsdf>
    <emitter type="constant"><rgb name="radiance" value="0.15 0.17 0.2"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate x="0.5" y="3" z="0.8"/></transform>
        <emitter type="area"><rgb name="radiance" value="14"/></emitter>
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
        <ref id="mat-Box" name="bsdf"/>
    </shape>
    <shape type="sphere">
        <transform name="to_world"><scale value="0.45"/><translate x="0.9" y="0.45" z="0.3"/></transform>
        <ref id="mat-Veil" name="bsdf"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.3"/><translate x="-0.35" y="0.3" z="-0.6"/></transform>
        <ref id="mat-Panel" name="bsdf"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="180"/><translate x="0.35" y="0.3" z="-0.6"/></transform>
        <ref id="mat-Panel" name="bsdf"/>
    </shape>
</scene>
