//! Triangle meshes and sphere sets: checked in Rust, then copied into Embree-owned buffers or
//! shared with Embree in place.

use glam::{Affine3A, Vec3};

use super::device::Device;
use super::error::{EmbreeError, MAX_EMBREE_COORDINATE};
use super::ray::RAY_MASK;
use super::sys;
use crate::math::sphere::Sphere;
use crate::mesh::SharedBuffer;

fn within_range(p: Vec3) -> bool {
    p.is_finite() && p.abs().max_element() <= MAX_EMBREE_COORDINATE
}

pub(crate) fn validate_triangle_mesh(positions: &[Vec3], triangles: &[[u32; 3]]) -> Result<(), EmbreeError> {
    if positions.is_empty() || triangles.is_empty() {
        return Err(EmbreeError::EmptyMesh);
    }
    if let Some(index) = positions.iter().position(|p| !within_range(*p)) {
        return Err(EmbreeError::PositionOutOfRange { index, position: positions[index].to_array() });
    }
    for (triangle, vertices) in triangles.iter().enumerate() {
        if let Some(&vertex) = vertices.iter().find(|&&v| v as usize >= positions.len()) {
            return Err(EmbreeError::IndexOutOfRange { triangle, vertex, vertex_count: positions.len() });
        }
    }
    Ok(())
}

pub(crate) fn validate_spheres(spheres: &[Sphere]) -> Result<(), EmbreeError> {
    if spheres.is_empty() {
        return Err(EmbreeError::NoSpheres);
    }
    let invalid = |s: &Sphere| {
        s.radius.is_nan()
            || s.radius <= 0.0
            || !within_range(s.center + s.radius)
            || !within_range(s.center - s.radius)
    };
    match spheres.iter().position(invalid) {
        Some(index) => Err(EmbreeError::InvalidSphere {
            index,
            center: spheres[index].center.to_array(),
            radius: spheres[index].radius,
        }),
        None => Ok(()),
    }
}

/// An Embree geometry under construction; released on drop (the scene keeps its own reference).
pub(crate) struct GeometryHandle {
    raw: sys::RTCGeometry,
}

impl GeometryHandle {
    fn new(device: &Device, kind: sys::RTCGeometryType) -> Result<Self, EmbreeError> {
        // SAFETY: the device is live for the duration of the call.
        let raw = unsafe { sys::rtcNewGeometry(device.raw(), kind) };
        device.check("geometry creation")?;
        if raw.is_null() {
            return Err(EmbreeError::Embree {
                operation: "geometry creation",
                code: "null geometry".into(),
                message: "rtcNewGeometry returned NULL".into(),
            });
        }
        // SAFETY: raw is a live geometry; every ray carries RAY_MASK.
        unsafe { sys::rtcSetGeometryMask(raw, RAY_MASK) };
        Ok(GeometryHandle { raw })
    }

    pub(crate) fn raw(&self) -> sys::RTCGeometry {
        self.raw
    }

    /// Allocates an Embree-owned buffer (padded by Embree for its SIMD loads) and fills it.
    fn fill_buffer<T: Copy>(
        &self,
        device: &Device,
        kind: sys::RTCBufferType,
        format: sys::RTCFormat,
        data: &[T],
    ) -> Result<(), EmbreeError> {
        let stride = std::mem::size_of::<T>();
        // SAFETY: raw is a live geometry; Embree allocates data.len() items of `stride` bytes.
        let target = unsafe { sys::rtcSetNewGeometryBuffer(self.raw, kind, 0, format, stride, data.len()) };
        device.check("buffer allocation")?;
        if target.is_null() {
            return Err(EmbreeError::Embree {
                operation: "buffer allocation",
                code: "null buffer".into(),
                message: format!("rtcSetNewGeometryBuffer of {} items failed", data.len()),
            });
        }
        // SAFETY: target holds data.len() * stride writable bytes, suitably aligned for T
        // (Embree aligns its buffers to 16 bytes), and cannot overlap the Rust slice.
        unsafe { std::ptr::copy_nonoverlapping(data.as_ptr(), target as *mut T, data.len()) };
        Ok(())
    }

    /// Hands Embree `data`'s own memory; the caller keeps `data` alive as long as the geometry.
    fn share_buffer<T: Copy>(
        &self,
        device: &Device,
        kind: sys::RTCBufferType,
        format: sys::RTCFormat,
        data: &SharedBuffer<T>,
    ) -> Result<(), EmbreeError> {
        let stride = std::mem::size_of::<T>();
        // SAFETY: raw is a live geometry; `data` holds data.len() items of `stride` bytes plus
        // the spare item Embree's padding rule asks for, aligned to 4 bytes, never modified.
        unsafe {
            sys::rtcSetSharedGeometryBuffer(
                self.raw,
                kind,
                0,
                format,
                data.as_ptr().cast(),
                0,
                stride,
                data.len(),
            )
        };
        device.check("shared buffer")
    }

    fn commit(&self, device: &Device) -> Result<(), EmbreeError> {
        // SAFETY: raw is a live geometry whose buffers are all set.
        unsafe { sys::rtcCommitGeometry(self.raw) };
        device.check("geometry commit")
    }
}

impl Drop for GeometryHandle {
    fn drop(&mut self) {
        // SAFETY: this handle owns one reference to a live geometry.
        unsafe { sys::rtcReleaseGeometry(self.raw) };
    }
}

#[cfg(any(test, feature = "internals"))]
pub(crate) fn triangle_mesh(
    device: &Device,
    positions: &[Vec3],
    triangles: &[[u32; 3]],
) -> Result<GeometryHandle, EmbreeError> {
    validate_triangle_mesh(positions, triangles)?;
    let geometry = GeometryHandle::new(device, sys::RTCGeometryType::RTC_GEOMETRY_TYPE_TRIANGLE)?;
    let packed: Vec<[f32; 3]> = positions.iter().map(|p| p.to_array()).collect();
    geometry.fill_buffer(
        device,
        sys::RTCBufferType::RTC_BUFFER_TYPE_VERTEX,
        sys::RTCFormat::RTC_FORMAT_FLOAT3,
        &packed,
    )?;
    geometry.fill_buffer(
        device,
        sys::RTCBufferType::RTC_BUFFER_TYPE_INDEX,
        sys::RTCFormat::RTC_FORMAT_UINT3,
        triangles,
    )?;
    geometry.commit(device)?;
    Ok(geometry)
}

/// A triangle mesh that reads `positions` and `triangles` in place (the scene keeps them alive).
pub(crate) fn shared_triangle_mesh(
    device: &Device,
    positions: &SharedBuffer<Vec3>,
    triangles: &SharedBuffer<[u32; 3]>,
) -> Result<GeometryHandle, EmbreeError> {
    validate_triangle_mesh(positions, triangles)?;
    let geometry = GeometryHandle::new(device, sys::RTCGeometryType::RTC_GEOMETRY_TYPE_TRIANGLE)?;
    let vertex = (sys::RTCBufferType::RTC_BUFFER_TYPE_VERTEX, sys::RTCFormat::RTC_FORMAT_FLOAT3);
    geometry.share_buffer(device, vertex.0, vertex.1, positions)?;
    let index = (sys::RTCBufferType::RTC_BUFFER_TYPE_INDEX, sys::RTCFormat::RTC_FORMAT_UINT3);
    geometry.share_buffer(device, index.0, index.1, triangles)?;
    geometry.commit(device)?;
    Ok(geometry)
}

/// An instance of the committed scene `prototype`, placed by `object_to_world`.
pub(crate) fn instance(
    device: &Device,
    prototype: sys::RTCScene,
    object_to_world: &Affine3A,
) -> Result<GeometryHandle, EmbreeError> {
    let columns = object_to_world.to_cols_array();
    if !columns.iter().all(|c| c.is_finite() && c.abs() <= MAX_EMBREE_COORDINATE) {
        return Err(EmbreeError::InvalidTransform(columns));
    }
    let geometry = GeometryHandle::new(device, sys::RTCGeometryType::RTC_GEOMETRY_TYPE_INSTANCE)?;
    // SAFETY: geometry and prototype are live, prototype is committed (the caller holds a
    // committed `Scene`); Embree copies the 12 floats of the column-major 3 × 4 transform.
    unsafe {
        sys::rtcSetGeometryInstancedScene(geometry.raw(), prototype);
        sys::rtcSetGeometryTransform(
            geometry.raw(),
            0,
            sys::RTCFormat::RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR,
            columns.as_ptr().cast(),
        );
    }
    geometry.commit(device)?;
    Ok(geometry)
}

pub(crate) fn sphere_set(device: &Device, spheres: &[Sphere]) -> Result<GeometryHandle, EmbreeError> {
    validate_spheres(spheres)?;
    let geometry = GeometryHandle::new(device, sys::RTCGeometryType::RTC_GEOMETRY_TYPE_SPHERE_POINT)?;
    let packed: Vec<[f32; 4]> =
        spheres.iter().map(|s| [s.center.x, s.center.y, s.center.z, s.radius]).collect();
    geometry.fill_buffer(
        device,
        sys::RTCBufferType::RTC_BUFFER_TYPE_VERTEX,
        sys::RTCFormat::RTC_FORMAT_FLOAT4,
        &packed,
    )?;
    geometry.commit(device)?;
    Ok(geometry)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embree_errors_come_back_with_embrees_message() {
        let device = Device::new().unwrap();
        let geometry =
            GeometryHandle::new(&device, sys::RTCGeometryType::RTC_GEOMETRY_TYPE_TRIANGLE).unwrap();
        // Float triangle indices: Embree rejects the buffer and reports why through the callback.
        let indices = [[0.0f32, 1.0, 2.0]];
        let result = geometry.fill_buffer(
            &device,
            sys::RTCBufferType::RTC_BUFFER_TYPE_INDEX,
            sys::RTCFormat::RTC_FORMAT_FLOAT3,
            &indices,
        );
        match result {
            Err(EmbreeError::Embree { operation, message, .. }) => {
                assert_eq!(operation, "buffer allocation");
                assert!(message.contains("format"), "message: {message}");
            }
            other => panic!("expected an Embree error, got {other:?}"),
        }
        // The error was taken: the device is clean again.
        assert_eq!(device.check("after"), Ok(()));
    }
}
