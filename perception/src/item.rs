//! Locating a food item on the cutting board in one camera frame: the pixels near the board
//! marker that differ from the board's own colour and lie within the board's outline, the
//! largest blob of them, its minimum-area rectangle, back-projected onto a horizontal plane.

use nalgebra::{Isometry3, Point3, Vector3};
use opencv::core::{self, Mat, Point, Point2f, Scalar, Vector, CV_32S, CV_8UC1};
use opencv::imgproc;
use opencv::prelude::*;

use crate::camera::Intrinsics;
use crate::error::VisionError;
use crate::layout::WorkspaceLayout;
use crate::markers::DetectedMarker;
use crate::pose::{back_project, camera_from_world, marker_in_world};

/// How an item is told from the board around it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ItemSearch {
    /// Half side of the square around the board marker searched, m (board plane).
    pub radius: f64,
    /// Colour distance from the board's (Euclidean, BGR grey levels) above which a pixel is
    /// foreign: the board's own grain and the camera noise stay below ≈ 20; a potato's skin
    /// is ≈ 45 from the board's wood, so the line sits between them.
    pub colour_threshold: f64,
    /// Smallest blob taken for an item, m² (board plane): a 2 × 2 cm piece.
    pub min_area: f64,
    /// Height above the board plane at which the outline is back-projected, m: the outline
    /// seen from above is where the item is widest (a lying cylinder's axis height, half the
    /// item's height for most foods).
    pub outline_height: f64,
}

impl Default for ItemSearch {
    fn default() -> Self {
        ItemSearch {
            radius: 0.3,
            colour_threshold: 30.0,
            min_area: 4e-4,
            outline_height: 0.02,
        }
    }
}

/// An item as vision found it. World frame, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocatedItem {
    /// Centre of the outline on the back-projection plane.
    pub centre: Vector3<f64>,
    /// Unit vector along the outline's long side (horizontal), with a non-negative world x
    /// component, so that one item always gives the same axis.
    pub axis: Vector3<f64>,
    /// Long side of the outline's minimum-area rectangle, m.
    pub length: f64,
    /// Short side of that rectangle, m (the item's width seen from above).
    pub width: f64,
    /// The outline's corners on the plane, in order.
    pub corners: [Vector3<f64>; 4],
    /// The item's colour as the camera sees it: the per-channel median over the blob shrunk
    /// by 2 px (so no board-blended edge pixel counts), RGB grey levels 0–255.
    pub colour: [f64; 3],
}

/// World point → pixel through a pinhole camera (`camera` maps world to camera coordinates;
/// lens distortion is not applied: the simulated camera has none).
fn project(camera: &Isometry3<f64>, k: &Intrinsics, p: &Vector3<f64>) -> Option<[f64; 2]> {
    let c = camera * Point3::from(*p);
    (c.z > 1e-6).then(|| [k.fx * c.x / c.z + k.cx, k.fy * c.y / c.z + k.cy])
}

fn polygon(points: &[[f64; 2]]) -> Vector<Point> {
    points
        .iter()
        .map(|p| Point::new(p[0].round() as i32, p[1].round() as i32))
        .collect()
}

/// The median BGR colour of the board in a ring around its marker (between 0.7 and 1.2 marker
/// sides from its centre, where nothing but board lies).
fn board_colour(
    image: &Mat,
    camera: &Isometry3<f64>,
    k: &Intrinsics,
    marker: &Isometry3<f64>,
    side: f64,
) -> Result<[f64; 3], VisionError> {
    let mut samples: [Vec<u8>; 3] = Default::default();
    for ring in [0.7, 0.85, 1.0, 1.2] {
        for step in 0..48 {
            let a = step as f64 * std::f64::consts::TAU / 48.0;
            let local = Point3::new(ring * side * a.cos(), ring * side * a.sin(), 0.0);
            let Some([u, v]) = project(camera, k, &(marker * local).coords) else {
                continue;
            };
            let (u, v) = (u.round() as i32, v.round() as i32);
            if u < 0 || v < 0 || u >= image.cols() || v >= image.rows() {
                continue;
            }
            let px = image.at_2d::<core::Vec3b>(v, u)?;
            for c in 0..3 {
                samples[c].push(px[c]);
            }
        }
    }
    if samples[0].len() < 16 {
        return Err(VisionError::Occluded(
            "too little of the board around its marker is in view".into(),
        ));
    }
    let mut colour = [0.0; 3];
    for (c, s) in samples.iter_mut().enumerate() {
        s.sort_unstable();
        colour[c] = s[s.len() / 2] as f64;
    }
    Ok(colour)
}

/// The board's outline in the image: the convex hull of every board-coloured patch of at
/// least `min_px` pixels in `region` (`foreign` is 255 where a pixel is unlike the board).
/// An item may span the board from edge to edge, splitting the board's colour in two, or hang
/// over its edge: within the hull its pixels are the item's, not the table's (a 24 cm cucumber
/// on a 25 cm board touched the table on both ends and was refused as `no_item`). `None` when
/// no patch is that large.
fn board_hull(foreign: &Mat, region: &Mat, min_px: i32) -> Result<Option<Mat>, VisionError> {
    let mut boardlike = Mat::default();
    core::bitwise_not(foreign, &mut boardlike, &core::no_array())?;
    let mut inside = Mat::default();
    core::bitwise_and(&boardlike, region, &mut inside, &core::no_array())?;
    let mut labels = Mat::default();
    let mut stats = Mat::default();
    let mut centroids = Mat::default();
    let n = imgproc::connected_components_with_stats(
        &inside,
        &mut labels,
        &mut stats,
        &mut centroids,
        8,
        CV_32S,
    )?;
    let mut points: Vector<Point> = Vector::new();
    for l in 1..n {
        if *stats.at_2d::<i32>(l, imgproc::CC_STAT_AREA)? < min_px {
            continue;
        }
        let mut patch = Mat::default();
        core::compare(&labels, &Scalar::all(l as f64), &mut patch, core::CMP_EQ)?;
        let mut contours: Vector<Vector<Point>> = Vector::new();
        imgproc::find_contours(
            &patch,
            &mut contours,
            imgproc::RETR_EXTERNAL,
            imgproc::CHAIN_APPROX_SIMPLE,
            Point::new(0, 0),
        )?;
        for c in contours.iter() {
            points.extend(c.iter());
        }
    }
    if points.len() < 3 {
        return Ok(None);
    }
    let mut hull: Vector<Point> = Vector::new();
    imgproc::convex_hull(&points, &mut hull, false, true)?;
    let mut mask = Mat::zeros(foreign.rows(), foreign.cols(), CV_8UC1)?.to_mat()?;
    let mut polys: Vector<Vector<Point>> = Vector::new();
    polys.push(hull);
    imgproc::fill_poly(
        &mut mask,
        &polys,
        Scalar::all(255.0),
        imgproc::LINE_8,
        0,
        Point::new(0, 0),
    )?;
    Ok(Some(mask))
}

/// Finds the item on the board whose marker is at `marker` (world pose, z out of the board)
/// with side `side`, seen by a camera at `camera` (world → camera). Fails `no_item` when no
/// blob of foreign colour lies wholly on the board near the marker.
pub fn locate_item(
    image: &Mat,
    camera: &Isometry3<f64>,
    k: &Intrinsics,
    marker: &Isometry3<f64>,
    side: f64,
    search: &ItemSearch,
) -> Result<LocatedItem, VisionError> {
    if image.empty() || image.channels() != 3 {
        return Err(VisionError::InvalidInput(
            "item location needs a non-empty BGR image".into(),
        ));
    }
    let board = board_colour(image, camera, k, marker, side)?;
    let corners_of = |half_x: f64, half_y: f64| -> Vec<[f64; 2]> {
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .filter_map(|(sx, sy)| {
                let local = Point3::new(sx * half_x, sy * half_y, 0.0);
                project(camera, k, &(marker * local).coords)
            })
            .collect()
    };
    let (rows, cols) = (image.rows(), image.cols());
    let mut region = Mat::zeros(rows, cols, CV_8UC1)?.to_mat()?;
    let roi = corners_of(search.radius, search.radius);
    if roi.len() < 4 {
        return Err(VisionError::InvalidInput(
            "the board marker is not in front of the camera".into(),
        ));
    }
    let mut polys: Vector<Vector<Point>> = Vector::new();
    polys.push(polygon(&roi));
    imgproc::fill_poly(
        &mut region,
        &polys,
        Scalar::all(255.0),
        imgproc::LINE_8,
        0,
        Point::new(0, 0),
    )?;
    // A blob that reaches the edge of the searched square runs on beyond it: the table around
    // the board, not an item on it. The square's edge, not the marker's hole cut below: an
    // item lying against the marker is still an item (a spaghetti squash beside it was
    // refused as `no_item`).
    let kernel = imgproc::get_structuring_element(
        imgproc::MORPH_ELLIPSE,
        core::Size::new(5, 5),
        Point::new(-1, -1),
    )?;
    let mut inner = Mat::default();
    imgproc::erode(
        &region,
        &mut inner,
        &kernel,
        Point::new(-1, -1),
        2,
        core::BORDER_CONSTANT,
        imgproc::morphology_default_border_value()?,
    )?;
    // The marker (and a margin for its quiet zone and blur) is not an item.
    let mut marker_poly: Vector<Vector<Point>> = Vector::new();
    marker_poly.push(polygon(&corners_of(0.65 * side, 0.65 * side)));
    imgproc::fill_poly(
        &mut region,
        &marker_poly,
        Scalar::all(0.0),
        imgproc::LINE_8,
        0,
        Point::new(0, 0),
    )?;

    // Colour distance from the board, per pixel.
    let mut float = Mat::default();
    image.convert_to(&mut float, core::CV_32FC3, 1.0, 0.0)?;
    let mut diff = Mat::default();
    core::subtract(
        &float,
        &Scalar::new(board[0], board[1], board[2], 0.0),
        &mut diff,
        &core::no_array(),
        -1,
    )?;
    let mut squared = Mat::default();
    core::multiply(&diff, &diff, &mut squared, 1.0, -1)?;
    let mut channels: Vector<Mat> = Vector::new();
    core::split(&squared, &mut channels)?;
    let mut sum = Mat::default();
    core::add(
        &channels.get(0)?,
        &channels.get(1)?,
        &mut sum,
        &core::no_array(),
        -1,
    )?;
    let mut sum3 = Mat::default();
    core::add(&sum, &channels.get(2)?, &mut sum3, &core::no_array(), -1)?;
    let mut foreign = Mat::default();
    imgproc::threshold(
        &sum3,
        &mut foreign,
        search.colour_threshold * search.colour_threshold,
        255.0,
        imgproc::THRESH_BINARY,
    )?;
    let mut foreign8 = Mat::default();
    foreign.convert_to(&mut foreign8, core::CV_8U, 1.0, 0.0)?;
    // Pixels per m² of board at the marker's distance.
    let depth = (camera * Point3::from(marker.translation.vector))
        .z
        .max(1e-6);
    let min_px = (search.min_area * k.fx * k.fy / (depth * depth)) as i32;
    let mut on_board = Mat::default();
    core::bitwise_and(&foreign8, &region, &mut on_board, &core::no_array())?;
    let mut mask = Mat::default();
    match board_hull(&foreign8, &region, min_px)? {
        Some(hull) => core::bitwise_and(&on_board, &hull, &mut mask, &core::no_array())?,
        None => mask = on_board,
    }
    let mut opened = Mat::default();
    imgproc::morphology_ex(
        &mask,
        &mut opened,
        imgproc::MORPH_OPEN,
        &kernel,
        Point::new(-1, -1),
        1,
        core::BORDER_CONSTANT,
        imgproc::morphology_default_border_value()?,
    )?;

    let mut labels = Mat::default();
    let mut stats = Mat::default();
    let mut centroids = Mat::default();
    let n = imgproc::connected_components_with_stats(
        &opened,
        &mut labels,
        &mut stats,
        &mut centroids,
        8,
        CV_32S,
    )?;
    let mut touches = vec![false; n.max(0) as usize];
    for v in 0..rows {
        for u in 0..cols {
            let label = *labels.at_2d::<i32>(v, u)?;
            if label > 0 && *inner.at_2d::<u8>(v, u)? == 0 {
                touches[label as usize] = true;
            }
        }
    }
    let best = (1..n)
        .filter(|&l| !touches[l as usize])
        .filter_map(|l| {
            stats
                .at_2d::<i32>(l, imgproc::CC_STAT_AREA)
                .ok()
                .map(|a| (l, *a))
        })
        .filter(|&(_, a)| a >= min_px)
        .max_by_key(|&(_, a)| a);
    let Some((label, _)) = best else {
        return Err(VisionError::NoItem(format!(
            "no blob of at least {:.0} cm² unlike the board within {:.0} cm of its marker \
             (unlike: more than {:.0} grey levels from the board's colour; an item of the \
             board's colour is not seen)",
            search.min_area * 1e4,
            search.radius * 100.0,
            search.colour_threshold
        )));
    };
    let mut blob = Mat::default();
    core::compare(&labels, &Scalar::all(label as f64), &mut blob, core::CMP_EQ)?;
    let mut contours: Vector<Vector<Point>> = Vector::new();
    imgproc::find_contours(
        &blob,
        &mut contours,
        imgproc::RETR_EXTERNAL,
        imgproc::CHAIN_APPROX_NONE,
        Point::new(0, 0),
    )?;
    let contour = contours
        .iter()
        .max_by_key(|c| c.len())
        .ok_or_else(|| VisionError::NoItem("the item blob has no outline".into()))?;
    let rect = imgproc::min_area_rect(&contour)?;
    let mut pts = [Point2f::default(); 4];
    rect.points(&mut pts)?;
    let plane = marker.translation.z + search.outline_height;
    let mut corners = [Vector3::zeros(); 4];
    for (c, p) in corners.iter_mut().zip(pts.iter()) {
        *c = back_project(camera, k, [p.x as f64, p.y as f64], plane).ok_or_else(|| {
            VisionError::InvalidInput("an outline corner's ray misses the board plane".into())
        })?;
    }
    let side_a = corners[1] - corners[0];
    let side_b = corners[2] - corners[1];
    let (long, short) = if side_a.norm() >= side_b.norm() {
        (side_a, side_b)
    } else {
        (side_b, side_a)
    };
    let mut axis = Vector3::new(long.x, long.y, 0.0).normalize();
    if axis.x < 0.0 || (axis.x == 0.0 && axis.y < 0.0) {
        axis = -axis;
    }
    let centre = corners.iter().sum::<Vector3<f64>>() / 4.0;
    let colour = blob_colour(image, &blob, &kernel)?;
    Ok(LocatedItem {
        centre,
        axis,
        length: long.norm(),
        width: short.norm(),
        corners,
        colour,
    })
}

/// The per-channel median colour (RGB) of `image` under `blob` eroded by `kernel`, or under
/// the whole blob when the erosion leaves nothing (a sliver).
fn blob_colour(image: &Mat, blob: &Mat, kernel: &Mat) -> Result<[f64; 3], VisionError> {
    let mut core_px = Mat::default();
    imgproc::erode(
        blob,
        &mut core_px,
        kernel,
        Point::new(-1, -1),
        1,
        core::BORDER_CONSTANT,
        imgproc::morphology_default_border_value()?,
    )?;
    let mask = if core::count_non_zero(&core_px)? > 0 {
        &core_px
    } else {
        blob
    };
    let mut histogram = [[0u32; 256]; 3];
    let mut count = 0u32;
    for v in 0..image.rows() {
        let (px, inside) = (image.at_row::<core::Vec3b>(v)?, mask.at_row::<u8>(v)?);
        for (p, m) in px.iter().zip(inside) {
            if *m != 0 {
                count += 1;
                for c in 0..3 {
                    histogram[c][p[c] as usize] += 1;
                }
            }
        }
    }
    let median = |h: &[u32; 256]| {
        let mut seen = 0;
        h.iter()
            .position(|n| {
                seen += n;
                2 * seen > count
            })
            .unwrap_or(0) as f64
    };
    // The frame is BGR.
    Ok([
        median(&histogram[2]),
        median(&histogram[1]),
        median(&histogram[0]),
    ])
}

/// [`locate_item`] on a frame whose markers are `markers`: the camera placed by the workspace
/// markers of `layout`, the board by its marker `id` (side `side`, m). Also returns the
/// outline's corners in pixels, for annotating the frame.
pub fn locate_item_in_frame(
    image: &Mat,
    markers: &[DetectedMarker],
    layout: &WorkspaceLayout,
    k: &Intrinsics,
    (id, side): (i32, f64),
    search: &ItemSearch,
) -> Result<(LocatedItem, Vec<[f64; 2]>), VisionError> {
    let camera = camera_from_world(markers, layout, k)?;
    let marker = marker_in_world(markers, id, side, layout, k)?;
    let item = locate_item(image, &camera, k, &marker, side, search)?;
    let outline = outline_pixels(&item, &camera, k);
    Ok((item, outline))
}

/// The outline's corners in the image, for annotating a frame.
pub fn outline_pixels(
    item: &LocatedItem,
    camera: &Isometry3<f64>,
    k: &Intrinsics,
) -> Vec<[f64; 2]> {
    item.corners
        .iter()
        .filter_map(|c| project(camera, k, c))
        .collect()
}
