<!-- Parity scene: a mirror sphere and a diffuse disk in the Cornell box; a wide film with the
     field of view given along y. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="5"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <string name="fov_axis" value="y"/>
        <transform name="to_world"><lookat origin="0.3, 1.2, 3.9" target="0, 0.9, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <include filename="cbox_walls.xml"/>
    <shape type="sphere">
        <point name="center" x="-0.35" y="0.45" z="-0.2"/>
        <float name="radius" value="0.45"/>
        <bsdf type="conductor"><rgb name="specular_reflectance" value="0.9, 0.85, 0.8"/></bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.3"/><rotate x="1" angle="-60"/><translate x="0.5" y="0.4" z="0.3"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.3, 0.8"/></bsdf></bsdf>
    </shape>
</scene>
