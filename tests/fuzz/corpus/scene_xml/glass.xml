<!-- Parity scene: smooth glass (a sphere) and rough glass (a GGX cube) in the Cornell box, with
     the caustics they focus on the floor; a thin dielectric pane in front of the back wall. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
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
    <shape type="sphere">
        <point name="center" x="-0.4" y="0.4" z="0.1"/>
        <float name="radius" value="0.4"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.25"/><rotate y="1" angle="30"/><translate x="0.45" y="0.27" z="0.2"/></transform>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.15"/>
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.4" y="0.3"/><translate x="0.3" y="1.2" z="-0.7"/></transform>
        <bsdf type="thindielectric"><rgb name="specular_transmittance" value="0.9, 0.7, 0.5"/></bsdf>
    </shape>
</scene>
