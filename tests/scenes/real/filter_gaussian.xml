<?xml version="1.0" encoding="utf-8"?>
<!-- Real-files corpus: the gaussian reconstruction filter on sharp edges (fragments/edges.xml). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 1.1, 3.2" target="0, 0.8, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="40"/>
            <integer name="height" value="32"/>
            <rfilter type="gaussian">
                <float name="stddev" value="0.4"/>
            </rfilter>
        </film>
    </sensor>
    <include filename="fragments/edges.xml"/>
</scene>
