<!-- tests/aov.rs: the albedo AOV of BSDFs without a diffuse colour of their own, which Mitsuba
     evaluates as pi f(wi, n): a rough conductor (left) and a rough dielectric (right). One sample
     at each pixel centre; the reference aov_albedo.exr by aov_reference.py. -->
<scene version="3.0.0">
    <integrator type="aov">
        <string name="aovs" value="alb:albedo"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 6" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="8"/>
            <rfilter type="box"/>
        </film>
        <sampler type="stratified">
            <integer name="sample_count" value="1"/>
        </sampler>
    </sensor>
    <shape type="sphere">
        <point name="center" x="1" y="0" z="0"/>
        <float name="radius" value="0.9"/>
        <bsdf type="roughconductor">
            <float name="alpha" value="0.3"/>
            <string name="material" value="Au"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1" y="0" z="0"/>
        <float name="radius" value="0.9"/>
        <bsdf type="roughdielectric">
            <float name="alpha" value="0.2"/>
            <string name="distribution" value="ggx"/>
        </bsdf>
    </shape>
</scene>
