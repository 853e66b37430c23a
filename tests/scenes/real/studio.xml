<?xml version="1.0" encoding="utf-8"?>
<!-- Real-files corpus: a scene in the style of Mitsuba 2's exporters and test scenes.
     Version 2.1.0; a search path for the assets; an include whose meshes are named relative to
     that search path (not to the include's folder); a forward reference (copper); a top-level
     area emitter referenced by id (lamp) with a flat spectrum (Mitsuba's purple white); spectra by
     wavelength; Mitsuba's default field of view (a 50 mm lens, no fov) and default filter (a
     gaussian, no rfilter); a rotation about a non-unit axis; unlimited depth with Russian
     roulette from Mitsuba's default rr_depth; serialized meshes (two of one file). -->
<scene version="2.1.0">
    <path value="common"/>
    <default name="spp" value="64"/>

    <integrator type="path">
        <integer name="max_depth" value="-1"/>
    </integrator>

    <sensor type="perspective">
        <transform name="to_world">
            <lookat origin="0, 1.4, 4.6" target="0, 0.55, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
            <string name="pixel_format" value="rgb"/>
            <string name="component_format" value="float32"/>
        </film>
    </sensor>

    <include filename="fragments/room.xml"/>

    <shape type="serialized">
        <string name="filename" value="meshes/knot.serialized"/>
        <transform name="to_world">
            <scale value="0.45"/>
            <rotate x="1" y="0" z="1" angle="50"/>
            <translate x="-0.55" y="0.62" z="0.2"/>
        </transform>
        <ref id="copper"/>
    </shape>

    <shape type="serialized">
        <string name="filename" value="meshes/knot.serialized"/>
        <integer name="shape_index" value="1"/>
        <transform name="to_world">
            <scale value="0.38"/>
            <translate x="0.75" y="0.38" z="0.5"/>
        </transform>
        <ref name="bsdf" id="spectral"/>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.7" y="0.4"/>
            <rotate x="1" angle="90"/>
            <translate y="2.4" z="0.3"/>
        </transform>
        <ref id="lamp"/>
    </shape>

    <bsdf type="roughconductor" id="copper">
        <string name="material" value="Cu"/>
        <float name="alpha" value="0.25"/>
        <string name="distribution" value="ggx"/>
    </bsdf>

    <bsdf type="diffuse" id="spectral">
        <spectrum name="reflectance" value="400:0.82, 450:0.75, 500:0.6, 550:0.45, 600:0.35, 650:0.3, 700:0.28"/>
    </bsdf>

    <emitter type="area" id="lamp">
        <spectrum name="radiance" value="7"/>
    </emitter>

    <!-- defined and never used: skipped (with a warning), as Mitsuba would not need it -->
    <bsdf type="diffuse" id="unused-paint">
        <rgb name="reflectance" value="0.2, 0.4, 0.6"/>
    </bsdf>
</scene>
