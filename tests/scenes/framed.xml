<!-- Parity scene: a crop window and a principal point offset, as Blender's exporter writes a
     camera with a shift (principal_point_offset_x/y) and as Mitsuba's hdrfilm crops its film.
     The film is 160x96; the image is its 64x48 window at (72, 20), and the offset (-0.06, 0.05)
     makes it look 0.06 of the film further left and 0.05 further down: the window holds the
     right wall's edge, the top of the sphere and the gold box's corner, whose edges would move
     with a wrong window. -->
<scene version="2.1.0">
    <default name="spp" value="64"/>
    <integrator type="path"><integer name="max_depth" value="5"/></integrator>
    <sensor type="perspective" id="Camera">
        <string name="fov_axis" value="x"/>
        <float name="fov" value="52"/>
        <float name="principal_point_offset_x" value="-0.06"/>
        <float name="principal_point_offset_y" value="0.05"/>
        <float name="near_clip" value="0.1"/>
        <float name="far_clip" value="100"/>
        <transform name="to_world"><lookat origin="0, 1, 3.6" target="0, 0.9, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="160"/>
            <integer name="height" value="96"/>
            <integer name="crop_offset_x" value="72"/>
            <integer name="crop_offset_y" value="20"/>
            <integer name="crop_width" value="64"/>
            <integer name="crop_height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <include filename="cbox_walls.xml"/>
    <shape type="sphere">
        <point name="center" x="0.4" y="0.4" z="0.2"/>
        <float name="radius" value="0.4"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.5, 0.8"/></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale x="0.3" y="0.6" z="0.3"/><rotate y="1" angle="20"/><translate x="-0.4" y="0.6" z="-0.35"/></transform>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.3"/>
            <string name="material" value="Au"/>
        </bsdf>
    </shape>
</scene>
