//! Marker poses from their corners: the camera's pose in the world from the workspace markers
//! (whose world corners are known), a marker's pose in the camera by solvePnP with
//! SOLVEPNP_IPPE_SQUARE, and their product: the marker (board) pose in the world.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use opencv::calib3d;
use opencv::core::{Mat, Point2f, Point3f, Vector, CV_64F};
use opencv::prelude::*;

use crate::camera::Intrinsics;
use crate::error::VisionError;
use crate::layout::WorkspaceLayout;
use crate::markers::{find_marker, DetectedMarker};

/// The camera matrix K as a 3×3 f64 Mat.
pub fn camera_matrix(k: &Intrinsics) -> Result<Mat, VisionError> {
    Ok(Mat::from_slice_2d(&[
        [k.fx, 0.0, k.cx],
        [0.0, k.fy, k.cy],
        [0.0, 0.0, 1.0],
    ])?)
}

fn distortion(k: &Intrinsics) -> Result<Mat, VisionError> {
    Ok(Mat::from_slice_2d(&[k.distortion])?)
}

fn image_points(markers: &[&DetectedMarker]) -> Vector<Point2f> {
    markers
        .iter()
        .flat_map(|m| m.corners.iter())
        .map(|c| Point2f::new(c[0] as f32, c[1] as f32))
        .collect()
}

fn isometry(rvec: &Mat, tvec: &Mat) -> Result<Isometry3<f64>, VisionError> {
    let mut r = Mat::default();
    calib3d::rodrigues(rvec, &mut r, &mut Mat::default())?;
    let mut m = Matrix3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] = *r.at_2d::<f64>(i as i32, j as i32)?;
        }
    }
    let t = Vector3::new(
        *tvec.at::<f64>(0)?,
        *tvec.at::<f64>(1)?,
        *tvec.at::<f64>(2)?,
    );
    Ok(Isometry3::from_parts(
        Translation3::from(t),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)),
    ))
}

fn solve(
    object: &Vector<Point3f>,
    image: &Vector<Point2f>,
    k: &Intrinsics,
    method: i32,
) -> Result<Isometry3<f64>, VisionError> {
    let mut rvec = Mat::zeros(3, 1, CV_64F)?.to_mat()?;
    let mut tvec = Mat::zeros(3, 1, CV_64F)?.to_mat()?;
    let ok = calib3d::solve_pnp(
        object,
        image,
        &camera_matrix(k)?,
        &distortion(k)?,
        &mut rvec,
        &mut tvec,
        false,
        method,
    )?;
    if !ok {
        return Err(VisionError::InvalidInput("solvePnP found no pose".into()));
    }
    isometry(&rvec, &tvec)
}

/// Pose of a square marker of side `side` (m) in the camera frame (x right, y down, z along
/// the optical axis): maps marker-local points to camera points.
pub fn marker_in_camera(
    marker: &DetectedMarker,
    side: f64,
    k: &Intrinsics,
) -> Result<Isometry3<f64>, VisionError> {
    if !(side.is_finite() && side > 0.0) {
        return Err(VisionError::InvalidInput(format!(
            "marker side must be positive, got {side} m"
        )));
    }
    let h = (side / 2.0) as f32;
    let object: Vector<Point3f> = [(-h, h), (h, h), (h, -h), (-h, -h)]
        .into_iter()
        .map(|(x, y)| Point3f::new(x, y, 0.0))
        .collect();
    solve(
        &object,
        &image_points(&[marker]),
        k,
        calib3d::SOLVEPNP_IPPE_SQUARE,
    )
}

/// A workspace marker with a corner this far from the camera fitted to all of them, px, is
/// taken to be partly hidden and left out: the detector still decodes a marker whose edge a
/// board covers, with the corners on that side found on the board's edge (1.7–2.5 px off
/// under the true camera, measured on the slicing cell), and a camera fitted to them put
/// the board 2 cm low. Clean corners land within 0.5 px of their projection
/// (`sim/tests/vision_ground_truth.rs`); a whole marker goes, not single corners, so noise on
/// a clean one cannot switch the camera between two subsets from frame to frame.
const MAX_CORNER_RESIDUAL_PX: f64 = 1.0;

/// The world → camera transform, from every visible workspace marker (their corners lie at
/// known world points on the table). Needs at least one of them. A marker whose corners do
/// not fit the others' camera (more than `MAX_CORNER_RESIDUAL_PX`) is dropped, the worst first,
/// while more than one remains.
pub fn camera_from_world(
    markers: &[DetectedMarker],
    layout: &WorkspaceLayout,
    k: &Intrinsics,
) -> Result<Isometry3<f64>, VisionError> {
    Ok(workspace_fit(markers, layout, k)?.camera)
}

/// The camera fitted to the workspace markers, and the corners it was fitted to.
struct WorkspaceFit {
    /// World → camera.
    camera: Isometry3<f64>,
    /// The corners kept: table-plane points relative to the workspace centre (m), and their
    /// pixels.
    object: Vector<Point3f>,
    image: Vector<Point2f>,
}

/// See [`camera_from_world`].
fn workspace_fit(
    markers: &[DetectedMarker],
    layout: &WorkspaceLayout,
    k: &Intrinsics,
) -> Result<WorkspaceFit, VisionError> {
    let mut seen: Vec<&DetectedMarker> = Vec::new();
    // Object points relative to the workspace centre: keeps f32 object points precise.
    let mut object: Vector<Point3f> = Vector::new();
    for placement in layout.markers() {
        if let Some(m) = find_marker(markers, placement.id) {
            seen.push(m);
            for w in placement.corners() {
                object.push(Point3f::new(
                    (w[0] - layout.centre[0]) as f32,
                    (w[1] - layout.centre[1]) as f32,
                    (w[2] - layout.table_z) as f32,
                ));
            }
        }
    }
    if seen.is_empty() {
        return Err(VisionError::MarkersNotFound(format!(
            "no workspace marker {:?} visible to locate the camera",
            layout.marker_ids
        )));
    }
    let workspace_in_world = Translation3::new(layout.centre[0], layout.centre[1], layout.table_z);
    loop {
        let image = image_points(&seen);
        let camera = solve(&object, &image, k, calib3d::SOLVEPNP_IPPE)?;
        if seen.len() > 1 {
            let residuals = corner_residuals(&object, &image, &camera, k)?;
            let (worst, residual) = residuals
                .chunks(4)
                .map(|r| r.iter().cloned().fold(0.0, f64::max))
                .enumerate()
                .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
            if residual > MAX_CORNER_RESIDUAL_PX {
                seen.remove(worst);
                object = object
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| i / 4 != worst)
                    .map(|(_, p)| p)
                    .collect();
                continue;
            }
        }
        return Ok(WorkspaceFit {
            camera: camera * workspace_in_world.inverse(),
            object,
            image,
        });
    }
}

/// How far each image point lies from the projection of its object point through `camera`
/// (object → camera frame), px, lens distortion included.
fn corner_residuals(
    object: &Vector<Point3f>,
    image: &Vector<Point2f>,
    camera: &Isometry3<f64>,
    k: &Intrinsics,
) -> Result<Vec<f64>, VisionError> {
    let r = camera.rotation.scaled_axis();
    let t = camera.translation.vector;
    let (r, t) = ([r.x, r.y, r.z], [t.x, t.y, t.z]);
    let rvec = Mat::from_slice(&r)?;
    let tvec = Mat::from_slice(&t)?;
    let mut projected: Vector<Point2f> = Vector::new();
    calib3d::project_points(
        object,
        &rvec,
        &tvec,
        &camera_matrix(k)?,
        &distortion(k)?,
        &mut projected,
        &mut Mat::default(),
        0.0,
    )?;
    Ok(projected
        .iter()
        .zip(image.iter())
        .map(|(p, q)| (((p.x - q.x) as f64).powi(2) + ((p.y - q.y) as f64).powi(2)).sqrt())
        .collect())
}

/// Pose of marker `id` in the world (marker-local → world), from its own corners and the
/// camera located by the workspace markers.
pub fn marker_in_world(
    markers: &[DetectedMarker],
    id: i32,
    side: f64,
    layout: &WorkspaceLayout,
    k: &Intrinsics,
) -> Result<Isometry3<f64>, VisionError> {
    let marker = find_marker(markers, id)
        .ok_or_else(|| VisionError::MarkersNotFound(format!("marker {id} is not visible")))?;
    let camera = camera_from_world(markers, layout, k)?;
    Ok(camera.inverse() * marker_in_camera(marker, side, k)?)
}

/// Pose of marker `id` known to lie level (its face horizontal, z up): the same corners as
/// [`marker_in_world`], read under that constraint.
///
/// The table plane's image is fixed by the workspace markers' homography far better than
/// the camera's pose is: a camera over a plane seen nearly head-on trades its tilt against
/// its position (on the slicing cell, corners 0.2 px apart between two frames moved the
/// fitted camera so that a board marker read through it jumped 3.5 mm). So the marker's
/// corners go through the homography onto the table, where the rays through them meet it;
/// those rays meet every horizontal plane in copies of that quadrilateral scaled about the
/// point under the camera by (camera height − plane height), and the plane on which the
/// copy's mean side is the marker's side is the marker's height. Only that 2 % scaling uses
/// the camera's position. Pixels are taken as undistorted (the simulated camera has none;
/// rectify a real lens's frames first, `rectify.rs`).
pub fn level_marker_in_world(
    markers: &[DetectedMarker],
    id: i32,
    side: f64,
    layout: &WorkspaceLayout,
    k: &Intrinsics,
) -> Result<Isometry3<f64>, VisionError> {
    let marker = find_marker(markers, id)
        .ok_or_else(|| VisionError::MarkersNotFound(format!("marker {id} is not visible")))?;
    let fit = workspace_fit(markers, layout, k)?;
    let eye = fit.camera.inverse().translation.vector;
    let table: Vector<Point2f> = fit.object.iter().map(|p| Point2f::new(p.x, p.y)).collect();
    let h = calib3d::find_homography_ext_def(&fit.image, &table)?;
    if h.rows() != 3 || h.cols() != 3 {
        return Err(VisionError::InvalidInput(
            "the workspace markers fix no table homography".into(),
        ));
    }
    let mut m = Matrix3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] = *h.at_2d::<f64>(i as i32, j as i32)?;
        }
    }
    let mut on_table = [Vector3::zeros(); 4];
    for (p, c) in on_table.iter_mut().zip(&marker.corners) {
        let q = m * Vector3::new(c[0], c[1], 1.0);
        if q.z.abs() < 1e-12 {
            return Err(VisionError::InvalidInput(format!(
                "marker {id}: a corner maps off the table"
            )));
        }
        *p = Vector3::new(
            q.x / q.z + layout.centre[0],
            q.y / q.z + layout.centre[1],
            layout.table_z,
        );
    }
    let sides = [0, 1, 2, 3].map(|i| (on_table[(i + 1) % 4] - on_table[i]).norm());
    let mean_side = sides.iter().sum::<f64>() / 4.0;
    if mean_side.is_nan() || mean_side <= 0.0 {
        return Err(VisionError::InvalidInput(format!(
            "marker {id}: its corners coincide"
        )));
    }
    // A level square seen through the table's homography stays a square; one whose sides
    // differ is partly hidden (the knife or the arm over it), and its height would be wrong
    // by as much: 1 % of side is 1 cm of height at 1 m.
    // A side found further out lengthens the two sides that meet it, so the aspect ratio
    // shows it better than any one side.
    let aspect = ((sides[0] + sides[2]) / (sides[1] + sides[3]) - 1.0).abs();
    let spread = sides
        .iter()
        .map(|s| (s / mean_side - 1.0).abs())
        .fold(aspect, f64::max);
    if spread > MAX_SIDE_SPREAD {
        return Err(VisionError::MarkersNotFound(format!(
            "marker {id} is partly hidden: it is {:.1} % off square",
            spread * 100.0
        )));
    }
    let scale = side / mean_side;
    let corners = on_table.map(|p| eye + (p - eye) * scale);
    let centre = corners.iter().sum::<Vector3<f64>>() / 4.0;
    // Corners run (−x, +y), (+x, +y), (+x, −y), (−x, −y) in the marker frame.
    let x = (corners[1] - corners[0]) + (corners[2] - corners[3]);
    let heading = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), x.y.atan2(x.x));
    Ok(Isometry3::from_parts(Translation3::from(centre), heading))
}

/// Largest relative difference of a level marker's side from their mean that is still a clean
/// read. Measured on the slicing cell's board marker (36 px a side), five scenes × eight
/// seeds: clean reads 0.03–0.73 % (the larger ones from how a turned board's edges fall on
/// the pixel grid, the same at every read of one pose); reads with the knife over an edge
/// 1.4–4.6 %. At 2 % a blade lying along the top edge passed at 1.6 % and read the board
/// 1.5 mm aside and 7 mm low (potato, seed 1, t = 134.8 s).
const MAX_SIDE_SPREAD: f64 = 0.01;

/// Pixel → the world point on the plane z = `z` along its viewing ray (`camera` maps world to
/// camera coordinates; lens distortion is not removed: the simulated camera has none).
pub(crate) fn back_project(
    camera: &Isometry3<f64>,
    k: &Intrinsics,
    px: [f64; 2],
    z: f64,
) -> Option<Vector3<f64>> {
    let inverse = camera.inverse();
    let origin = inverse.translation.vector;
    let ray = inverse.rotation * Vector3::new((px[0] - k.cx) / k.fx, (px[1] - k.cy) / k.fy, 1.0);
    if ray.z.abs() < 1e-9 {
        return None;
    }
    let t = (z - origin.z) / ray.z;
    (t > 0.0).then(|| origin + ray * t)
}

/// The engine's pose value of an isometry (position m, quaternion [w, x, y, z]).
pub fn to_pose(iso: &Isometry3<f64>) -> sous_engine::Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    sous_engine::Pose {
        position: [t.x, t.y, t.z],
        orientation: [q.w, q.i, q.j, q.k],
    }
}

/// Distance (m) and rotation angle (rad) between two poses.
pub fn pose_difference(a: &sous_engine::Pose, b: &sous_engine::Pose) -> (f64, f64) {
    let d: f64 = (0..3)
        .map(|i| (a.position[i] - b.position[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    let qa = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        a.orientation[0],
        a.orientation[1],
        a.orientation[2],
        a.orientation[3],
    ));
    let qb = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        b.orientation[0],
        b.orientation[1],
        b.orientation[2],
        b.orientation[3],
    ));
    (d, qa.angle_to(&qb))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn intrinsics() -> Intrinsics {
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

    /// Projects world points with a camera 0.8 m above the workspace centre looking down.
    fn project(camera: &Isometry3<f64>, k: &Intrinsics, w: [f64; 3]) -> [f64; 2] {
        let p = camera * nalgebra::Point3::new(w[0], w[1], w[2]);
        [k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy]
    }

    #[test]
    fn recovers_camera_and_board_poses_from_exact_corners() {
        let k = intrinsics();
        let layout = WorkspaceLayout::default();
        // Camera looking straight down (x right, y toward world −y), 0.8 m above the centre.
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let eye = Vector3::new(0.52, -0.03, 0.8);
        let camera_in_world = Isometry3::from_parts(Translation3::from(eye), rotation);
        let camera = camera_in_world.inverse();
        let mut markers: Vec<DetectedMarker> = layout
            .markers()
            .iter()
            .map(|p| DetectedMarker {
                id: p.id,
                corners: p.corners().map(|w| project(&camera, &k, w)),
            })
            .collect();
        let board = crate::layout::MarkerPlacement {
            id: 7,
            centre: [0.62, 0.05, 0.03],
            yaw: 0.3,
            side: 0.06,
        };
        markers.push(DetectedMarker {
            id: 7,
            corners: board.corners().map(|w| project(&camera, &k, w)),
        });
        let found = camera_from_world(&markers, &layout, &k).unwrap();
        assert!((found.translation.vector - camera.translation.vector).norm() < 1e-4);
        let pose = to_pose(&marker_in_world(&markers, 7, 0.06, &layout, &k).unwrap());
        let truth = sous_engine::Pose {
            position: board.centre,
            orientation: {
                let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3);
                [q.w, q.i, q.j, q.k]
            },
        };
        let (d, angle) = pose_difference(&pose, &truth);
        assert!(d < 1e-4 && angle < 1e-3, "{d} m, {angle} rad");
        assert!(matches!(
            marker_in_world(&markers, 9, 0.06, &layout, &k),
            Err(VisionError::MarkersNotFound(_))
        ));
        assert!(marker_in_camera(&markers[0], 0.0, &k).is_err());
    }
}
