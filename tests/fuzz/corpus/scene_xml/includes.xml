<scene version="3.0.0">
    <default name="res" value="16"/>
    <include filename="a.xml"/>
    <shape type="ref" id="floor"/>
    <include filename="b.xml"/>
</scene>
%%%%
<scene version="3.0.0">
    <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.5"/></bsdf>
    <shape type="rectangle" id="floor"><ref id="grey"/></shape>
</scene>
%%%%
<scene version="3.0.0">
    <include filename="c.xml"/>
    <sensor type="perspective"><float name="fov" value="45"/>
        <film type="hdrfilm"><integer name="width" value="$res"/><integer name="height" value="$res"/></film>
    </sensor>
</scene>
%%%%
<scene version="3.0.0">
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>
