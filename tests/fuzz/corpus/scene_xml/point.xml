<!-- Parity scene: a point light beside the Cornell box's area light, over a diffuse sphere. -->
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
    <emitter type="point">
        <point name="position" x="-0.5" y="1.5" z="0.5"/>
        <rgb name="intensity" value="1.5, 2.0, 3.0"/>
    </emitter>
    <shape type="sphere">
        <point name="center" x="0.2" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.5"/></bsdf>
    </shape>
</scene>
