//! Ground truth of a dough mission, read from the simulator's dough model (not the camera):
//! the outline's extent along several axes, its equivalent diameter, thickness statistics over
//! the rolled sheet and the volume drift. The report's metrics come from here.

use sous_perception::MEASURING_AXES;
use sous_report::metrics::shape_error;
use sous_sim::camera::{ThicknessMap, DOUGH_EDGE_THICKNESS};
use sous_sim::dough::DoughSheet;

/// Axes the extent is measured along, spread over half a turn: every 5°, the camera
/// pipeline's own fan, so the truth judges exactly the axes the mission was steered by and the
/// two differ only by the camera's error. (A 12-axis truth every 15° disagreed with a finer
/// camera by catching notches on some axes and missing them on others; a 10° camera under a
/// 5° truth said 4.9 % where the truth had 6.6 %, a lobe between its axes.)
const AXES: usize = MEASURING_AXES;
/// Points of an outline polygon for the plot.
const OUTLINE_POINTS: usize = 72;
/// Thickness statistics skip the rim (outside this fraction of the equivalent radius), where
/// the dough tapers to nothing whatever the rolling did; seed 003 measures thickness at
/// points on the sheet, not on its edge.
const INNER_FRACTION: f64 = 0.8;

/// The outline as the renderer draws it (thicker than [`DOUGH_EDGE_THICKNESS`]): polygon and
/// centroid, world x–y, m.
pub struct Outline {
    pub points: Vec<[f64; 2]>,
    pub centroid: [f64; 2],
}

/// The truth at the end of a mission.
pub struct DoughTruth {
    pub shape_error: f64,
    pub diameter_m: f64,
    pub thickness_mean_m: f64,
    pub thickness_std_m: f64,
    pub volume_drift: f64,
}

fn map_of(dough: &DoughSheet) -> ThicknessMap {
    let m = dough.thickness_map();
    ThicknessMap {
        origin: m.origin,
        cell_size: m.cell_size,
        nx: m.nx,
        ny: m.ny,
        thickness: m.values.to_vec(),
    }
}

/// The dough's outline now, `None` when there is no dough left to see.
pub fn outline(dough: &DoughSheet) -> Option<Outline> {
    let map = map_of(dough);
    let centroid = map.footprint(2).centroid;
    if !centroid[0].is_finite() {
        return None;
    }
    let points = (0..OUTLINE_POINTS)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / OUTLINE_POINTS as f64;
            let r = map.reach(centroid, a);
            [centroid[0] + r * a.cos(), centroid[1] + r * a.sin()]
        })
        .collect();
    Some(Outline { points, centroid })
}

/// Measures the dough against a circle of `target` diameter (m); `initial_volume` (m³) is the
/// volume at the start.
pub fn measure(dough: &DoughSheet, target: f64, initial_volume: Option<f64>) -> DoughTruth {
    let map = map_of(dough);
    let fp = map.footprint(2);
    let diameter_m = (4.0 * fp.area / std::f64::consts::PI).sqrt();
    let extents: Vec<f64> = if fp.centroid[0].is_finite() {
        (0..AXES)
            .map(|k| {
                let a = k as f64 * std::f64::consts::PI / AXES as f64;
                map.reach(fp.centroid, a) + map.reach(fp.centroid, a + std::f64::consts::PI)
            })
            .collect()
    } else {
        Vec::new()
    };
    let shape_error = shape_error(&extents, target).unwrap_or(f64::NAN);
    let inner = INNER_FRACTION * diameter_m / 2.0;
    let mut inside = Vec::new();
    for j in 0..map.ny {
        for i in 0..map.nx {
            let x = map.origin[0] + (i as f64 + 0.5) * map.cell_size;
            let y = map.origin[1] + (j as f64 + 0.5) * map.cell_size;
            let h = map.thickness[j * map.nx + i];
            let r = ((x - fp.centroid[0]).powi(2) + (y - fp.centroid[1]).powi(2)).sqrt();
            if h >= DOUGH_EDGE_THICKNESS && r <= inner {
                inside.push(h);
            }
        }
    }
    let n = inside.len().max(1) as f64;
    let mean = inside.iter().sum::<f64>() / n;
    let var = inside.iter().map(|h| (h - mean).powi(2)).sum::<f64>() / n;
    let volume_drift = match initial_volume {
        Some(v0) if v0 > 0.0 => (dough.volume() - v0) / v0,
        _ => 0.0,
    };
    DoughTruth {
        shape_error,
        diameter_m,
        thickness_mean_m: mean,
        thickness_std_m: var.sqrt(),
        volume_drift,
    }
}
