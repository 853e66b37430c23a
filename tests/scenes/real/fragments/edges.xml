<?xml version="1.0" encoding="utf-8"?>
<!-- Included by the filter scenes: sharp edges for a reconstruction filter to blur. A bright
     emitter panel seen directly over a dark back wall, a checkerboard floor, a white box. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.85"/>
                <rgb name="color1" value="0.05"/>
                <transform name="to_uv">
                    <scale value="6"/>
                </transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="3" y="2"/>
            <translate y="2" z="-1"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.05"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.5" y="0.3"/>
            <translate x="0.6" y="1.2" z="-0.9"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6, 5.5, 5"/>
        </emitter>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate y="1" angle="30"/>
            <translate x="-0.5" y="0.3" z="0.1"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8"/>
        </bsdf>
    </shape>
    <emitter type="point">
        <point name="position" x="-1" y="2.5" z="2"/>
        <rgb name="intensity" value="6"/>
    </emitter>
</scene>
