<!-- spot_directional's floor and spheres (../shared/scenes/mitsuba/features/spot_directional.xml)
     lit instead by a rectangle light standing on the floor beside the copper sphere, facing it:
     the floor and the spheres receive its light from close by and at grazing angles, where
     sampling it by area is noisy. For measuring solid-angle sampling of rectangle lights
     (issue #18): see tests/light_sampling.rs. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.2, 4.2" target="0, 0.55, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="160"/><integer name="height" value="120"/>
            <string name="pixel_format" value="rgb"/><rfilter type="box"/>
        </film>
    </sensor>

    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale x="4" y="1" z="4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
    </shape>
    <!-- the light: 1.6 (along z) x 0.8, its lower edge 0.02 above the floor, facing -x -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.8" y="0.4" z="1"/><rotate y="1" angle="-90"/><translate x="1.75" y="0.42" z="0.2"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="10, 10, 10"/></emitter>
    </shape>

    <shape type="sphere">
        <point name="center" value="-1.15, 0.5, 0"/><float name="radius" value="0.5"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.3"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0.5, 0"/><float name="radius" value="0.5"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.8, 0.3"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="1.15, 0.5, 0"/><float name="radius" value="0.5"/>
        <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.15"/><string name="material" value="Cu"/></bsdf>
    </shape>
</scene>
