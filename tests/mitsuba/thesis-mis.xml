<?xml version="1.0"?>
<!-- The MIS test scene of Veach's thesis (ch. 9, the lecture's figure): four glossy plates of
     decreasing roughness under four sphere lights of equal power whose radii span 30x. The plates
     are GGX rough conductors here (Mitsuba 3 has no Ward BSDF); geometry from scenes/veach-mis. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="width" value="384"/>
    <default name="height" value="256"/>
    <integrator type="direct">
        <integer name="emitter_samples" value="1"/>
        <integer name="bsdf_samples" value="1"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="42"/>
        <string name="fov_axis" value="y"/>
        <transform name="to_world">
            <lookat origin="0, 3.2, 6.5" target="0, 0.9, -0.2" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="twosided" id="wall">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.4, 0.4, 0.4"/>
        </bsdf>
    </bsdf>
    <shape type="obj">
        <string name="filename" value="../../scenes/veach-mis/room.obj"/>
        <boolean name="face_normals" value="true"/>
        <ref id="wall"/>
    </shape>
    <shape type="obj">
        <string name="filename" value="../../scenes/veach-mis/plate1.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="twosided">
            <bsdf type="roughconductor">
                <string name="material" value="none"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.2"/>
                <rgb name="specular_reflectance" value="0.6, 0.6, 0.6"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="../../scenes/veach-mis/plate2.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="twosided">
            <bsdf type="roughconductor">
                <string name="material" value="none"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.07"/>
                <rgb name="specular_reflectance" value="0.6, 0.6, 0.6"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="../../scenes/veach-mis/plate3.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="twosided">
            <bsdf type="roughconductor">
                <string name="material" value="none"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.02"/>
                <rgb name="specular_reflectance" value="0.6, 0.6, 0.6"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="../../scenes/veach-mis/plate4.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="twosided">
            <bsdf type="roughconductor">
                <string name="material" value="none"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.005"/>
                <rgb name="specular_reflectance" value="0.6, 0.6, 0.6"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-2.25" y="3.0" z="-2.6"/>
        <float name="radius" value="0.03"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="800.0"/>
        </emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.75" y="3.0" z="-2.6"/>
        <float name="radius" value="0.1"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="72.0"/>
        </emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.75" y="3.0" z="-2.6"/>
        <float name="radius" value="0.3"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="8.0"/>
        </emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.25" y="3.0" z="-2.6"/>
        <float name="radius" value="0.9"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="0.888889"/>
        </emitter>
    </shape>
</scene>
