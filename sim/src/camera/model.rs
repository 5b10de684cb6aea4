//! Pinhole camera model of the simulated cell: intrinsics and the camera's pose in the world,
//! projection of world points, and the plane-to-image homography H = K [r1 r2 z·r3 + t] that
//! the renderer warps flat layers through. Pixel centres are at integer coordinates.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use sous_perception::{Intrinsics, WorkspaceLayout};

/// A pinhole camera: `camera_in_world` maps camera-frame points (x right, y down, z along the
/// optical axis; OpenCV's convention) to world points (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraModel {
    /// Focal lengths, principal point and image size (px), distortion coefficients.
    pub intrinsics: Intrinsics,
    /// The camera (optical) frame in the world frame.
    pub camera_in_world: Isometry3<f64>,
}

/// 640×480, fx = fy = 700 px (a 49° horizontal field of view), no distortion.
pub fn default_intrinsics() -> Intrinsics {
    Intrinsics {
        fx: 700.0,
        fy: 700.0,
        cx: 319.5,
        cy: 239.5,
        width: 640,
        height: 480,
        distortion: [0.0; 5],
    }
}

impl CameraModel {
    /// A camera at `eye` looking at `target` (world, m), with world `+y` pointing up the image
    /// as nearly as the view direction allows. `None` when `eye == target` or the camera looks
    /// straight along y.
    pub fn look_at(intrinsics: Intrinsics, eye: [f64; 3], target: [f64; 3]) -> Option<Self> {
        let eye_v = Vector3::from(eye);
        let z = (Vector3::from(target) - eye_v).try_normalize(1e-9)?;
        let up = Vector3::y();
        let y = -(up - z * up.dot(&z)).try_normalize(1e-9)?;
        let x = y.cross(&z);
        let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
        Some(CameraModel {
            intrinsics,
            camera_in_world: Isometry3::from_parts(
                Translation3::from(eye_v),
                UnitQuaternion::from_rotation_matrix(&rotation),
            ),
        })
    }

    /// The default view of a workspace: 0.78 m above the table and 0.15 m toward −y from the
    /// workspace centre, looking at the centre (about 11° off vertical, so the table-to-image
    /// homography has real perspective).
    pub fn above_workspace(layout: &WorkspaceLayout) -> Self {
        let [cx, cy] = layout.centre;
        let eye = [cx, cy - 0.15, layout.table_z + 0.78];
        let target = [cx, cy, layout.table_z];
        // The eye is never at the target nor straight along y, so look_at always succeeds.
        match Self::look_at(default_intrinsics(), eye, target) {
            Some(model) => model,
            None => CameraModel {
                intrinsics: default_intrinsics(),
                camera_in_world: Isometry3::translation(eye[0], eye[1], eye[2]),
            },
        }
    }

    /// World → camera transform.
    pub fn world_to_camera(&self) -> Isometry3<f64> {
        self.camera_in_world.inverse()
    }

    /// Pixel coordinates of a world point, `None` behind the camera.
    pub fn project(&self, world: [f64; 3]) -> Option<[f64; 2]> {
        let p = self.world_to_camera() * Point3::from(world);
        if p.z <= 1e-9 {
            return None;
        }
        let k = &self.intrinsics;
        Some([k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy])
    }

    /// The homography from world (x, y) on the horizontal plane at height `z` to pixels:
    /// K [r1 r2 z·r3 + t] with [R | t] the world → camera transform.
    pub fn plane_homography(&self, z: f64) -> Matrix3<f64> {
        let w2c = self.world_to_camera();
        let r = w2c.rotation.to_rotation_matrix().into_inner();
        let t = w2c.translation.vector + r.column(2) * z;
        let k = &self.intrinsics;
        let kmat = Matrix3::new(k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
        kmat * Matrix3::from_columns(&[r.column(0).into_owned(), r.column(1).into_owned(), t])
    }

    /// Where the ray through pixel (u, v) meets the horizontal plane at height `z`; `None` when
    /// it does not (ray parallel to or pointing away from the plane).
    pub fn pixel_on_plane(&self, pixel: [f64; 2], z: f64) -> Option<[f64; 3]> {
        let k = &self.intrinsics;
        let dir_cam = Vector3::new((pixel[0] - k.cx) / k.fx, (pixel[1] - k.cy) / k.fy, 1.0);
        let dir = self.camera_in_world.rotation * dir_cam;
        let origin = self.camera_in_world.translation.vector;
        if dir.z.abs() < 1e-12 {
            return None;
        }
        let s = (z - origin.z) / dir.z;
        if s <= 0.0 {
            return None;
        }
        let p = origin + dir * s;
        Some([p.x, p.y, p.z])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_view_sees_the_workspace_centre_near_the_image_centre_and_y_up() {
        let layout = WorkspaceLayout::default();
        let cam = CameraModel::above_workspace(&layout);
        let c = cam.project([0.5, 0.0, 0.0]).unwrap();
        assert!(
            (c[0] - 319.5).abs() < 1e-9 && (c[1] - 239.5).abs() < 1e-9,
            "{c:?}"
        );
        let right = cam.project([0.6, 0.0, 0.0]).unwrap();
        let far = cam.project([0.5, 0.1, 0.0]).unwrap();
        assert!(right[0] > c[0] + 80.0 && (right[1] - c[1]).abs() < 1e-9);
        assert!(far[1] < c[1] - 80.0, "world +y runs up the image");
        // Every workspace marker is in the frame with room to spare.
        for m in layout.markers() {
            for w in m.corners() {
                let p = cam.project(w).unwrap();
                assert!(
                    p[0] > 40.0 && p[0] < 600.0 && p[1] > 20.0 && p[1] < 460.0,
                    "{p:?}"
                );
            }
        }
    }

    #[test]
    fn homography_and_back_projection_agree_with_projection() {
        let cam = CameraModel::above_workspace(&WorkspaceLayout::default());
        let h = cam.plane_homography(0.03);
        let w = [0.41, 0.07, 0.03];
        let p = cam.project(w).unwrap();
        let q = h * Vector3::new(w[0], w[1], 1.0);
        assert!((q.x / q.z - p[0]).abs() < 1e-9 && (q.y / q.z - p[1]).abs() < 1e-9);
        let back = cam.pixel_on_plane(p, 0.03).unwrap();
        assert!((back[0] - w[0]).abs() < 1e-12 && (back[1] - w[1]).abs() < 1e-12);
        assert!(CameraModel::look_at(default_intrinsics(), w, w).is_none());
    }
}
