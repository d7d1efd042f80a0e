<scene version="3.0.0">
    <default name="spp" value="4"/>
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 1, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="stratified"><integer name="sample_count" value="$spp"/><integer name="seed" value="3"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/><rfilter type="gaussian"/></film>
    </sensor>
    <bsdf type="twosided" id="white"><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf></bsdf>
    <bsdf type="roughconductor" id="metal"><string name="material" value="Au"/><float name="alpha" value="0.2"/></bsdf>
    <texture type="checkerboard" id="checks"><rgb name="color0" value="0.1"/><rgb name="color1" value="0.9"/></texture>
    <shape type="shapegroup" id="ball">
        <shape type="sphere"><float name="radius" value="0.3"/><ref id="metal"/></shape>
        <shape type="cube"><transform name="to_world"><scale value="0.1"/><translate y="0.5"/></transform></shape>
    </shape>
    <shape type="instance"><ref id="ball"/><transform name="to_world"><rotate y="1" angle="30"/><translate x="1"/></transform></shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform>
        <bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world"><matrix value="1 0 0 0 0 1 0 2 0 0 1 0 0 0 0 1"/></transform>
        <emitter type="area"><spectrum name="radiance" value="400:1, 500:2, 600:1"/></emitter>
    </shape>
    <shape type="cylinder"><point name="p0" x="0" y="0" z="0"/><point name="p1" value="0, 1, 0"/><ref id="white"/></shape>
    <emitter type="point"><point name="position" value="0, 3, 0"/><rgb name="intensity" value="5"/></emitter>
    <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
    <include filename="other.xml"/>
</scene>
