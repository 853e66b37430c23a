<?xml version="1.0" encoding="utf-8"?>
<!-- Included by ../studio.xml: the floor, the back wall and a pillar. The pillar's mesh is
     named as the main file's search path (<path value="common"/>) finds it, not as this
     folder would. (Face normals: smooth normals bent 50 degrees over the prism's edges would
     show where Mitsuba's path tracer and its particle tracer disagree: docs/assets.md.) -->
<scene version="2.0.0">
    <bsdf type="twosided" id="floor-paint">
        <bsdf type="diffuse">
            <spectrum name="reflectance" value="400:0.55, 550:0.6, 700:0.62"/>
        </bsdf>
    </bsdf>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="floor-paint"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="3" y="1.5"/>
            <translate y="1.5" z="-1.2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3, 0.45, 0.35"/>
        </bsdf>
    </shape>
    <shape type="ply">
        <string name="filename" value="meshes/pillar.ply"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world">
            <scale x="0.5" y="0.5" z="1.6"/>
            <rotate x="1" angle="-90"/>
            <translate x="0.2" z="-0.6"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.7, 0.6, 0.5"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>
