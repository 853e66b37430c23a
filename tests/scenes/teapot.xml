<!-- Parity scene: the teapot Cornell box. The teapot is rayfilm's own tessellation of Newell's
     Bezier patches (teapot.ply, written by build/tests/teapot_ply) with its vertex normals. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="5"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="39.3077"/>
        <transform name="to_world"><lookat origin="0, 1, 3.9" target="0, 1, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <include filename="cbox_walls.xml"/>
    <shape type="ply">
        <string name="filename" value="teapot.ply"/>
        <transform name="to_world">
            <translate x="-0.26"/><scale value="0.3"/><rotate x="1" angle="-90"/><rotate y="1" angle="30"/><translate z="-0.1"/>
        </transform>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf></bsdf>
    </shape>
</scene>
