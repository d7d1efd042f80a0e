<!-- A large rectangle light close above a floor and three spheres: receivers see it at short
     distance and grazing angles, where sampling its triangles by area is noisy (the factor
     distance^2 / cos). For measuring solid-angle sampling of area lights (issue #18): see
     tests/light_sampling.rs. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 0.9, 4.0" target="0, 0.35, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="160"/><integer name="height" value="120"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale x="4" y="1" z="4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
    </shape>
    <!-- the light: 3 x 2, facing down, 1.1 above the floor -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.5" y="1" z="1"/><rotate x="1" angle="90"/><translate x="0" y="1.1" z="0"/></transform>
        <emitter type="area"><rgb name="radiance" value="2, 2, 2"/></emitter>
    </shape>
    <shape type="sphere">
        <point name="center" value="-0.9, 0.35, 0"/><float name="radius" value="0.35"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.3"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0.35, 0.3"/><float name="radius" value="0.35"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.8, 0.3"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.9, 0.35, 0"/><float name="radius" value="0.35"/>
        <bsdf type="roughconductor"><float name="alpha" value="0.2"/><string name="material" value="Cu"/></bsdf>
    </shape>
</scene>
