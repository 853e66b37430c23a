<?xml version="1.0" encoding="utf-8"?>
<!-- Real-files corpus: what the camera sees. The camera stands behind a wall that its
     near_clip cuts away; its far_clip cuts off a distant wall so that the sky shows;
     hide_emitters hides the lamp in view (and the sky itself) but not their light; the lookat
     has no up (Mitsuba makes one from the view direction); a cylinder. (Mitsuba 3.9.1's
     scalar_rgb crashes when instances meet near_clip and hide_emitters: masked.xml has them.) -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="5"/>
        <boolean name="hide_emitters" value="true"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <float name="near_clip" value="0.8"/>
        <float name="far_clip" value="9"/>
        <transform name="to_world">
            <lookat origin="0.3, 1.2, 3.5" target="0, 0.7, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="40"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <!-- the wall right in front of the camera, inside its near clip -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <translate z="3.1"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.9, 0.1, 0.1"/>
            </bsdf>
        </bsdf>
    </shape>
    <!-- beyond the far clip (and low enough not to lie behind the lamp: Mitsuba's camera rays
         forget the far clip once they pass a hidden emitter) -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="8" y="1.2"/>
            <translate z="-8"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.9"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.45"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.5" y="0.3"/>
            <rotate x="1" angle="30"/>
            <translate x="0.2" y="1.6" z="-0.6"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6, 6, 5"/>
        </emitter>
    </shape>
    <shape type="cylinder">
        <point name="p0" x="-0.7" y="0" z="-0.3"/>
        <point name="p1" x="-0.7" y="1.3" z="-0.3"/>
        <float name="radius" value="0.18"/>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.2, 0.4, 0.8"/>
            </bsdf>
        </bsdf>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.4, 0.5, 0.7"/>
    </emitter>
</scene>
