<?xml version="1.0"?>
<!-- A disk light turned to face down over a diffuse disk, seen through a crop window of the
     film: the disk's +z front, its to_world and the crop's offset all show in the image. The
     light's BSDF is two-sided and the camera sees its back, which stays black: an area emitter
     emits from its front alone, whatever its BSDF. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <integrator type="direct">
        <integer name="emitter_samples" value="2"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <string name="fov_axis" value="smaller"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 2.6" target="0, 0.2, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="96"/>
            <integer name="height" value="72"/>
            <integer name="crop_offset_x" value="24"/>
            <integer name="crop_offset_y" value="16"/>
            <integer name="crop_width" value="64"/>
            <integer name="crop_height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="disk">
        <transform name="to_world">
            <scale value="1.2"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.7, 0.5, 0.3"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world">
            <scale value="0.25"/>
            <rotate x="1" angle="90"/>
            <translate x="0.4" y="0.9" z="-0.2"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="12, 11, 9"/>
        </emitter>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.15"/>
            <translate x="-0.2" y="0.15" z="0.2"/>
        </transform>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.05"/>
    </emitter>
</scene>
