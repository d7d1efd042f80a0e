<!-- Rough conductors (issue #17): GGX alpha 0.2 with gold's eta and k, Beckmann alpha 0.4
     with copper's, both isotropic, and GGX 0.3 with material="none", on a diffuse floor
     under a constant environment. The reference roughconductor.exr is Mitsuba 3.9.1's, at
     8192 spp (render_reference.py, beside this file). -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="6"/>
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
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
            <rgb name="eta" value="0.143, 0.374, 1.442"/>
            <rgb name="k" value="3.983, 2.385, 1.603"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.4"/>
            <rgb name="eta" value="0.2, 0.92, 1.1"/>
            <rgb name="k" value="3.91, 2.45, 2.14"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="1.1, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.3"/>
        </bsdf>
    </shape>
</scene>
