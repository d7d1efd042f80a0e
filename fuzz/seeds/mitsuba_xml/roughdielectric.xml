<!-- Rough and thin glass (issue #17): a GGX alpha 0.1 roughdielectric of bk7 in air, a
     Beckmann alpha 0.35 one of index 1.33 (water), and a thindielectric (bk7 in air), on a
     diffuse floor under a constant environment. The reference roughdielectric.exr is
     Mitsuba 3.9.1's (render_reference.py, beside this file; the spp is in
     tests/rough_glass.rs). -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="10"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="0, 1.0, 4.5" target="0, 0.45, 0" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="96"/>
            <integer name="height" value="64"/>
            <rfilter type="box"/>
        </film>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
    </sensor>
    <emitter type="constant">
        <rgb name="radiance" value="0.5, 0.55, 0.6"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.4, 0.4, 0.4"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-1.1, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.1"/>
            <string name="int_ior" value="bk7"/>
            <string name="ext_ior" value="air"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.35"/>
            <float name="int_ior" value="1.33"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="1.1, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="thindielectric"/>
    </shape>
</scene>
