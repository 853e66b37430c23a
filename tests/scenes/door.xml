<!-- Difficult visibility (Veach's door): two rooms divided by a wall with a door left ajar, a
     vertical gap 4 cm wide (no door leaf: the gap is what matters). The only light is in the
     far room, facing the far room's back wall: no light passes the gap before a bounce, so
     the camera's room is lit only by light that bounced in the far room and found the gap,
     and the camera sees a sliver of the lit far room through it. Camera paths reach the light
     only through the gap and light paths reach the camera's room only through it
     (a parity scene, tests/test_scene_files.cpp; the equal-time benchmark, bench/equal_time.py). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <integrator type="path"><integer name="max_depth" value="6"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="70"/>
        <transform name="to_world"><lookat origin="-0.3, 1.1, 1.9" target="0.2, 0.7, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="twosided" id="wall"><bsdf type="diffuse"><rgb name="reflectance" value="0.75, 0.73, 0.7"/></bsdf></bsdf>
    <bsdf type="twosided" id="floor"><bsdf type="diffuse"><rgb name="reflectance" value="0.55, 0.45, 0.35"/></bsdf></bsdf>
    <!-- the two rooms: x -1..1, y 0..2, z -2..2 (the camera's room z > 0) -->
    <shape type="cube">
        <transform name="to_world"><scale x="1" y="1" z="2"/><translate y="1"/></transform>
        <ref id="wall"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.999" y="1.999"/><rotate x="1" angle="-90"/><translate y="0.001"/></transform>
        <ref id="floor"/>
    </shape>
    <!-- the dividing wall, 4 cm thick, with the door left ajar: a gap at x 0.25..0.29 -->
    <shape type="cube">
        <transform name="to_world"><scale x="0.625" y="1" z="0.02"/><translate x="-0.375" y="1"/></transform>
        <ref id="wall"/>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale x="0.355" y="1" z="0.02"/><translate x="0.645" y="1"/></transform>
        <ref id="wall"/>
    </shape>
    <!-- the light, in the far room, facing its back wall (z = -2) -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.25" y="0.25"/><rotate y="1" angle="180"/><translate x="-0.3" y="1.2" z="-1.2"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.78"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="240, 220, 180"/></emitter>
    </shape>
</scene>
