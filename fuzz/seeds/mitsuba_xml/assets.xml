<!-- Names the files fuzz_targets/common.rs writes beside each input: two OBJ and two PLY
     meshes, a PNG texture and environment map, an OpenEXR texture and an included scene part. -->
<scene version="3.0.0">
    <default name="spp" value="4"/>
    <include filename="part.xml"/>
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 1, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/></film>
    </sensor>
    <bsdf type="diffuse" id="tex">
        <texture type="bitmap" name="reflectance">
            <string name="filename" value="tiles.png"/>
            <string name="filter_type" value="nearest"/>
        </texture>
    </bsdf>
    <shape type="obj">
        <string name="filename" value="quad.obj"/>
        <transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/></transform>
        <ref id="tex"/>
    </shape>
    <shape type="obj">
        <string name="filename" value="fan.obj"/>
        <boolean name="face_normals" value="true"/>
        <ref id="grey"/>
    </shape>
    <shape type="ply">
        <string name="filename" value="quad.ply"/>
        <transform name="to_world"><translate x="1"/></transform>
        <bsdf type="roughconductor">
            <texture type="bitmap" name="alpha"><string name="filename" value="sky.exr"/></texture>
        </bsdf>
    </shape>
    <shape type="ply">
        <string name="filename" value="binary.ply"/>
        <emitter type="area"><rgb name="radiance" value="2"/></emitter>
    </shape>
    <emitter type="envmap">
        <string name="filename" value="tiles.png"/>
        <float name="scale" value="0.5"/>
    </emitter>
</scene>
