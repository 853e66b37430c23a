<!-- Parity scene: depth of field: a thin-lens camera focused on the back wall, the rough sphere
     and the box in front of it blurred. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="5"/></integrator>
    <sensor type="thinlens">
        <float name="fov" value="39.3077"/>
        <float name="aperture_radius" value="0.3"/>
        <float name="focus_distance" value="4.9"/>
        <transform name="to_world"><lookat origin="0, 1, 3.9" target="0, 1, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <include filename="cbox_walls.xml"/>
    <shape type="sphere">
        <point name="center" x="0.35" y="0.45" z="0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.25"/>
            <rgb name="eta" value="0.143, 0.374, 1.442"/>
            <rgb name="k" value="3.983, 2.385, 1.603"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale x="0.25" y="0.5" z="0.25"/><rotate y="1" angle="-25"/><translate x="-0.45" y="0.5" z="-0.3"/></transform>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.08"/>
            <string name="material" value="none"/>
            <rgb name="specular_reflectance" value="0.8"/>
        </bsdf>
    </shape>
</scene>
