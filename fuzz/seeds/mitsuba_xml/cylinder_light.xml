<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 2, 5" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="256"/></sampler>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/><rfilter type="box"/></film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
    </shape>
    <shape type="cylinder">
        <point name="p0" value="-1, 0.2, 0"/><point name="p1" value="-1, 1.5, 0.3"/><float name="radius" value="0.15"/>
        <emitter type="area"><rgb name="radiance" value="5, 4, 3"/></emitter>
    </shape>
    <shape type="cylinder">
        <point name="p0" value="0, 0, 0"/><point name="p1" value="0, 1, 0"/><float name="radius" value="0.4"/>
        <transform name="to_world"><rotate z="1" angle="20"/><translate x="0.6"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.7, 0.3"/></bsdf></bsdf>
    </shape>
</scene>
