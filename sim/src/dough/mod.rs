//! Dough on the table as a heightfield of thickness over square cells: its initial shapes, its
//! rheology, and the queries others ask of it (thickness, volume, outline, statistics). How the
//! rolling pin flattens and spreads it is in `rolling.rs`.

pub mod config;
mod rolling;

use nalgebra::{Matrix2, Vector2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub use config::{DoughConfig, DoughLawConfig, DoughShape, MaterialConfigError};

/// Rheology of the dough: rigid–(nearly) elastic below the yield stress, viscous flow above.
///
/// Modelling assumptions and sources (SI units):
/// - `yield_stress` σ_y = 500 Pa: wheat-flour/pizza doughs have apparent yield stresses of
///   order 10²–10³ Pa; the value is an assumption within that order, not a measurement.
/// - `viscosity` η = 1·10⁴ Pa·s: an order of magnitude. Lee et al. (J. Food Eng. 103(3):294,
///   2011) fit hard-wheat dough by power laws, shear K = 1387 Pa·sⁿ, n = 0.38 and extensional
///   K_E = 3.53·10⁵ Pa·sᵐ, m = 0.38; at the ~2 s⁻¹ strain rates under a rolling pin these give
///   ≈ 9·10² Pa·s (shear) and ≈ 2·10⁵ Pa·s (extension). Rolling is a squeeze flow between
///   the two, so 10⁴ Pa·s is taken, Newtonian (the power law is not modelled).
/// - `elastic_modulus` E = 3·10⁴ Pa: dough storage moduli G′ are of order 10⁴ Pa at 1 Hz,
///   E ≈ 3G′ for an incompressible solid. It only sets the small elastic indentation
///   (σ_y·h/E ≈ 2 % of the thickness) that springs back when the pin leaves.
/// - `density` ρ = 1100 kg/m³ (a 0.2 kg ball ≈ 180 cm³).
/// - `max_damping` = 2000 N·s/m: not physics but numerics. The viscous pressure over a
///   whole patch acts on the pin like a damper of c = Σ η·A_cell/(h·n_z²) (≈ 8·10³ N·s/m for
///   a 0.24 m pin on 3 mm dough); the arm applies it explicitly at 1 kHz, which diverges
///   once c·dt/m > 2. The viscosity is scaled down on any step where c would exceed this
///   cap, so a tool of ≥ 2 kg effective mass sees c·dt/m ≤ 1.
///
/// Consequence for missions: the yield pressure over a thin sheet's contact patch carries
/// only a few newtons (500 Pa × 0.24 m × 10 mm ≈ 1.2 N) and the viscous part at most
/// `max_damping` × sink rate, so a pin pressed with a constant force of tens of newtons
/// sinks to the table within a stroke (measured: 20 N and 40 N presses on a 2 kg
/// impedance-held pin). The sheet's thickness is set by the height the pin rolls at, as in
/// seed 003's position-controlled rolling primitives; the table must stop the pin. The
/// squeeze-flow stiffening of thin layers (pressure ∝ (w/h)²) is not modelled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoughLaw {
    /// Yield stress σ_y, Pa.
    pub yield_stress: f64,
    /// Newtonian viscosity η of the flow above yield, Pa·s.
    pub viscosity: f64,
    /// Elastic modulus E of the unyielded dough, Pa.
    pub elastic_modulus: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Cap on the damping the viscous term puts on the pin, N·s/m (numerical guard).
    pub max_damping: f64,
}

impl Default for DoughLaw {
    /// The values and sources listed above.
    fn default() -> Self {
        DoughLaw {
            yield_stress: 500.0,
            viscosity: 1.0e4,
            elastic_modulus: 3.0e4,
            density: 1100.0,
            max_damping: 2000.0,
        }
    }
}

/// Contact cells the sheet holds room for at construction: a 0.4 m pin on a 3 cm wide patch
/// of 2 mm cells. A larger patch grows the buffer once; steps never allocate after that.
const CONTACT_CAPACITY: usize = 4096;

/// Dough on a flat table as thickness over a regular grid of square cells (world frame, z up).
///
/// Cell `(i, j)` covers `[x0 + i·c, x0 + (i+1)·c) × [y0 + j·c, y0 + (j+1)·c)`; values are
/// thicknesses above the table plane in metres. The dough is incompressible: the rolling pin
/// moves volume, never creates or destroys it.
#[derive(Clone, Debug)]
pub struct DoughSheet {
    origin: Vector2<f64>,
    cell: f64,
    nx: usize,
    ny: usize,
    table_z: f64,
    thickness: Vec<f64>,
    law: DoughLaw,
    /// Per row, the cell range `[i0, i1)` under the pin this step (scratch, sized once).
    row_spans: Vec<(usize, usize)>,
    /// The cells in contact with the pin this step (scratch, reused).
    contacts: Vec<rolling::Contact>,
    /// The contact cells that yield this step and the thickness each loses (scratch).
    yields: Vec<rolling::Yield>,
    /// An upper bound of every cell's thickness (m), refreshed to the exact maximum after a
    /// few steps that moved dough: it narrows the strip under the pin that can touch the dough.
    thickness_bound: f64,
    steps_since_bound: u32,
}

/// A read-only view of the thickness grid, for the camera renderer.
#[derive(Clone, Copy, Debug)]
pub struct ThicknessMap<'a> {
    /// World x–y of the corner of cell (0, 0) (m).
    pub origin: [f64; 2],
    /// Cell side (m).
    pub cell_size: f64,
    /// Cells along world x.
    pub nx: usize,
    /// Cells along world y.
    pub ny: usize,
    /// Table plane height, world z (m).
    pub table_z: f64,
    /// Thickness (m), row-major: `values[j * nx + i]` is cell (i, j).
    pub values: &'a [f64],
}

/// The region where the dough is thicker than a threshold, as a camera would segment it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outline {
    /// Area (m²).
    pub area: f64,
    /// Centroid, world x–y (m).
    pub centroid: [f64; 2],
    /// Diameter of the circle of the same area (m).
    pub equivalent_diameter: f64,
    /// Major diameter of the ellipse with the same second moments (m).
    pub major_diameter: f64,
    /// Minor diameter of that ellipse (m).
    pub minor_diameter: f64,
    /// Direction of the major axis from world x (rad).
    pub orientation: f64,
}

/// Thickness statistics over the cells thicker than a threshold (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThicknessStats {
    /// Number of cells counted.
    pub cells: usize,
    /// Mean thickness (m).
    pub mean: f64,
    /// Population standard deviation of the thickness (m).
    pub std_dev: f64,
    /// Thinnest counted cell (m).
    pub min: f64,
    /// Thickest cell (m).
    pub max: f64,
}

impl DoughSheet {
    /// An empty sheet (no dough) over `nx × ny` cells of side `cell` whose corner is `origin`.
    pub fn empty(
        origin: [f64; 2],
        cell: f64,
        nx: usize,
        ny: usize,
        table_z: f64,
        law: DoughLaw,
    ) -> Self {
        DoughSheet {
            origin: Vector2::new(origin[0], origin[1]),
            cell,
            nx,
            ny,
            table_z,
            thickness: vec![0.0; nx * ny],
            law,
            row_spans: vec![(0, 0); ny],
            contacts: Vec::with_capacity(CONTACT_CAPACITY),
            yields: Vec::with_capacity(CONTACT_CAPACITY),
            thickness_bound: f64::INFINITY,
            steps_since_bound: 0,
        }
    }

    /// Builds the initial dough a scene describes; the config is validated first.
    pub fn from_config(c: &DoughConfig) -> Result<Self, MaterialConfigError> {
        c.validate()?;
        let nx = (c.grid_size[0] / c.cell_size).round() as usize;
        let ny = (c.grid_size[1] / c.cell_size).round() as usize;
        let origin = [
            c.centre[0] - nx as f64 * c.cell_size / 2.0,
            c.centre[1] - ny as f64 * c.cell_size / 2.0,
        ];
        let law = DoughLaw {
            yield_stress: c.law.yield_stress,
            viscosity: c.law.viscosity,
            elastic_modulus: c.law.elastic_modulus,
            density: c.law.density,
            max_damping: c.law.max_damping,
        };
        let mut sheet = DoughSheet::empty(origin, c.cell_size, nx, ny, c.table_height, law);
        let r = c.diameter / 2.0;
        let (cy, sy) = (c.yaw.cos(), c.yaw.sin());
        // Outline radius as a function of the direction from the centre (in the shape frame)
        // and the profile inside it as a function of the normalised radius ρ ∈ [0, 1].
        let harmonics = blob_harmonics(c.seed, c.roughness);
        let b = c.minor_diameter.unwrap_or(c.diameter) / 2.0;
        let outline = |theta: f64| -> f64 {
            match c.shape {
                DoughShape::Ball | DoughShape::Disc => r,
                DoughShape::Ellipse => {
                    let (ct, st) = (theta.cos(), theta.sin());
                    r * b / ((b * ct).powi(2) + (r * st).powi(2)).sqrt()
                }
                DoughShape::Blob => {
                    r * (1.0
                        + harmonics
                            .iter()
                            .map(|&(k, a, ph)| a * (k * theta + ph).cos())
                            .sum::<f64>())
                }
            }
        };
        // Ball: spherical cap of base radius r and height H; the height follows from the
        // volume if that is what the scene gives. Blob: the same domed profile.
        let cap_height = |v: f64| -> f64 {
            // V(H) = πH(3r² + H²)/6 is monotone in H: bisection on (0, r].
            let (mut lo, mut hi) = (0.0, r);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if std::f64::consts::PI * mid * (3.0 * r * r + mid * mid) / 6.0 < v {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        let domed = matches!(c.shape, DoughShape::Ball | DoughShape::Blob);
        let height = match (c.thickness, c.volume) {
            (Some(t), _) => t,
            (None, Some(v)) if domed => cap_height(v),
            // Flat shapes: any height, the volume is matched by the rescaling below.
            _ => 0.01,
        };
        let sphere_r = (r * r + height * height) / (2.0 * height);
        for j in 0..ny {
            for i in 0..nx {
                let p = sheet.cell_centre(i, j);
                let (dx, dy) = (p.x - c.centre[0], p.y - c.centre[1]);
                // Into the shape frame (major axis along x).
                let (u, v) = (cy * dx + sy * dy, -sy * dx + cy * dy);
                let rho = (u * u + v * v).sqrt();
                let edge = outline(v.atan2(u));
                if rho >= edge {
                    continue;
                }
                sheet.thickness[j * nx + i] = if domed {
                    // The cap profile, with the radial coordinate stretched to the outline.
                    let s = rho / edge * r;
                    (sphere_r * sphere_r - s * s).sqrt() - (sphere_r - height)
                } else {
                    height
                };
            }
        }
        // The raster misses the continuous volume by edge cells; rescale so the sheet holds
        // exactly the volume the scene asked for (or the analytic one for a given thickness).
        let target = match (c.volume, c.thickness) {
            (Some(v), _) => v,
            (None, Some(t)) => match c.shape {
                DoughShape::Ball => std::f64::consts::PI * t * (3.0 * r * r + t * t) / 6.0,
                DoughShape::Disc => std::f64::consts::PI * r * r * t,
                DoughShape::Ellipse => std::f64::consts::PI * r * b * t,
                // A blob's volume is whatever its random outline encloses.
                DoughShape::Blob => sheet.volume(),
            },
            (None, None) => sheet.volume(),
        };
        let raster = sheet.volume();
        if raster > 0.0 {
            let k = target / raster;
            sheet.thickness.iter_mut().for_each(|h| *h *= k);
        }
        Ok(sheet)
    }

    /// World x–y of the centre of cell (i, j).
    pub fn cell_centre(&self, i: usize, j: usize) -> Vector2<f64> {
        self.origin + Vector2::new((i as f64 + 0.5) * self.cell, (j as f64 + 0.5) * self.cell)
    }

    /// The dough's rheology.
    pub fn law(&self) -> &DoughLaw {
        &self.law
    }

    /// Table plane height, world z (m).
    pub fn table_z(&self) -> f64 {
        self.table_z
    }

    /// Total dough volume (m³).
    pub fn volume(&self) -> f64 {
        self.thickness.iter().sum::<f64>() * self.cell * self.cell
    }

    /// Thickness at world (x, y), bilinear between cell centres; zero off the grid (m).
    pub fn thickness_at(&self, x: f64, y: f64) -> f64 {
        let fx = (x - self.origin.x) / self.cell - 0.5;
        let fy = (y - self.origin.y) / self.cell - 0.5;
        if !(fx > -1.0 && fy > -1.0 && fx < self.nx as f64 && fy < self.ny as f64) {
            return 0.0;
        }
        let (i0, j0) = (fx.floor(), fy.floor());
        let (tx, ty) = (fx - i0, fy - j0);
        let at = |i: f64, j: f64| -> f64 {
            if i < 0.0 || j < 0.0 || i >= self.nx as f64 || j >= self.ny as f64 {
                0.0
            } else {
                self.thickness[j as usize * self.nx + i as usize]
            }
        };
        (1.0 - ty) * ((1.0 - tx) * at(i0, j0) + tx * at(i0 + 1.0, j0))
            + ty * ((1.0 - tx) * at(i0, j0 + 1.0) + tx * at(i0 + 1.0, j0 + 1.0))
    }

    /// The whole thickness grid, borrowed (no copy).
    pub fn thickness_map(&self) -> ThicknessMap<'_> {
        ThicknessMap {
            origin: [self.origin.x, self.origin.y],
            cell_size: self.cell,
            nx: self.nx,
            ny: self.ny,
            table_z: self.table_z,
            values: &self.thickness,
        }
    }

    /// The outline of the cells thicker than `threshold` (m); `None` when there are none.
    pub fn outline(&self, threshold: f64) -> Option<Outline> {
        let (mut n, mut sx, mut sy) = (0usize, 0.0, 0.0);
        for j in 0..self.ny {
            for i in 0..self.nx {
                if self.thickness[j * self.nx + i] > threshold {
                    let p = self.cell_centre(i, j);
                    n += 1;
                    sx += p.x;
                    sy += p.y;
                }
            }
        }
        if n == 0 {
            return None;
        }
        let (mx, my) = (sx / n as f64, sy / n as f64);
        let mut cov = Matrix2::zeros();
        for j in 0..self.ny {
            for i in 0..self.nx {
                if self.thickness[j * self.nx + i] > threshold {
                    let d = self.cell_centre(i, j) - Vector2::new(mx, my);
                    cov += d * d.transpose();
                }
            }
        }
        // A cell's own extent adds c²/12 to the variance along each axis.
        cov /= n as f64;
        cov += Matrix2::identity() * (self.cell * self.cell / 12.0);
        let area = n as f64 * self.cell * self.cell;
        let (a, b, d) = (cov[(0, 0)], cov[(0, 1)], cov[(1, 1)]);
        let mean = 0.5 * (a + d);
        let half_gap = (0.25 * (a - d).powi(2) + b * b).sqrt();
        // A uniform ellipse of semi-axis s has variance s²/4 along it: diameter = 4√λ.
        Some(Outline {
            area,
            centroid: [mx, my],
            equivalent_diameter: (4.0 * area / std::f64::consts::PI).sqrt(),
            major_diameter: 4.0 * (mean + half_gap).sqrt(),
            minor_diameter: 4.0 * (mean - half_gap).max(0.0).sqrt(),
            orientation: 0.5 * (2.0 * b).atan2(a - d),
        })
    }

    /// Length of the dough along the line through `through` (world x–y) in direction
    /// `angle` from world x: the distance between the first points on either side where the
    /// thickness falls to `threshold`, marched in quarter-cell steps (m). Seed 003 judges
    /// the shape by this length along two axes through the centroid.
    pub fn extent_along(&self, through: [f64; 2], angle: f64, threshold: f64) -> f64 {
        let step = self.cell / 4.0;
        let limit = (self.nx + self.ny) as f64 * self.cell;
        let (dx, dy) = (angle.cos(), angle.sin());
        let reach = |sign: f64| {
            let mut t = 0.0;
            while t < limit
                && self.thickness_at(through[0] + sign * t * dx, through[1] + sign * t * dy)
                    > threshold
            {
                t += step;
            }
            t
        };
        if self.thickness_at(through[0], through[1]) <= threshold {
            return 0.0;
        }
        reach(1.0) + reach(-1.0)
    }

    /// Thickness statistics over the cells thicker than `threshold` (m).
    pub fn thickness_stats(&self, threshold: f64) -> Option<ThicknessStats> {
        let inside = || self.thickness.iter().copied().filter(|&h| h > threshold);
        let cells = inside().count();
        if cells == 0 {
            return None;
        }
        let mean = inside().sum::<f64>() / cells as f64;
        let var = inside().map(|h| (h - mean).powi(2)).sum::<f64>() / cells as f64;
        Some(ThicknessStats {
            cells,
            mean,
            std_dev: var.sqrt(),
            min: inside().fold(f64::INFINITY, f64::min),
            max: inside().fold(0.0, f64::max),
        })
    }
}

/// The blob's outline harmonics `(k, amplitude, phase)` for k = 2..=5, amplitudes falling as
/// 1/(k−1) so the outline stays smooth; Σ|a_k| ≤ 2.09·roughness < 1 for roughness ≤ 0.4, so
/// the outline radius stays positive (star-shaped).
fn blob_harmonics(seed: u64, roughness: f64) -> [(f64, f64, f64); 4] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut h = [(0.0, 0.0, 0.0); 4];
    for (n, slot) in h.iter_mut().enumerate() {
        let k = (n + 2) as f64;
        let a = roughness * rng.random_range(-1.0..1.0) / (k - 1.0);
        let phase = rng.random_range(0.0..std::f64::consts::TAU);
        *slot = (k, a, phase);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(yaml: &str) -> DoughConfig {
        serde_yaml::from_str(yaml).unwrap()
    }

    #[test]
    fn a_ball_holds_the_volume_asked_for_and_is_a_cap() {
        let s = DoughSheet::from_config(&config(
            "shape: ball\ncentre: [0.4, 0.1]\ndiameter: 0.11\nvolume: 1.5e-4\n",
        ))
        .unwrap();
        assert!((s.volume() - 1.5e-4).abs() < 1e-12);
        // Cap height for V = 150 cm³ on r = 55 mm: πH(3r² + H²)/6 = V → H ≈ 29 mm.
        let top = s.thickness_at(0.4, 0.1);
        assert!((top - 0.0290).abs() < 0.0015, "top {top}");
        let o = s.outline(1e-4).unwrap();
        assert!((o.equivalent_diameter - 0.11).abs() < 0.004, "{o:?}");
        assert!((o.centroid[0] - 0.4).abs() < 1e-3 && (o.centroid[1] - 0.1).abs() < 1e-3);
        assert_eq!(s.thickness_at(0.4 + 0.06, 0.1), 0.0);
    }

    #[test]
    fn a_disc_has_uniform_thickness_and_its_stats_say_so() {
        let s = DoughSheet::from_config(&config(
            "shape: disc\ncentre: [0, 0]\ndiameter: 0.24\nthickness: 0.0033\n",
        ))
        .unwrap();
        let v = std::f64::consts::PI * 0.12f64.powi(2) * 0.0033;
        assert!((s.volume() - v).abs() < 1e-12);
        let st = s.thickness_stats(1e-4).unwrap();
        assert!(
            (st.mean - 0.0033).abs() < 0.0001 && st.std_dev < 1e-9,
            "{st:?}"
        );
        let o = s.outline(1e-4).unwrap();
        assert!((o.equivalent_diameter - 0.24).abs() < 0.003);
        assert!((o.major_diameter - o.minor_diameter).abs() < 0.003, "{o:?}");
    }

    #[test]
    fn an_ellipse_reports_its_axes_and_orientation() {
        let s = DoughSheet::from_config(&config(
            "shape: ellipse\ncentre: [0, 0]\ndiameter: 0.2\nminor_diameter: 0.1\nyaw: 0.5\nthickness: 0.005\n",
        ))
        .unwrap();
        let o = s.outline(1e-4).unwrap();
        // Half the thickness: where the bilinear surface crosses the rastered rim.
        let along = s.extent_along(o.centroid, 0.5, 0.0025);
        let across = s.extent_along(o.centroid, 0.5 + std::f64::consts::FRAC_PI_2, 0.0025);
        assert!(
            (along - 0.2).abs() < 0.003 && (across - 0.1).abs() < 0.003,
            "{along} {across}"
        );
        assert_eq!(s.extent_along([0.3, 0.3], 0.0, 1e-4), 0.0);
        assert!((o.major_diameter - 0.2).abs() < 0.004, "{o:?}");
        assert!((o.minor_diameter - 0.1).abs() < 0.004, "{o:?}");
        assert!((o.orientation - 0.5).abs() < 0.02, "{o:?}");
    }

    #[test]
    fn a_blob_is_irregular_reproducible_and_seed_dependent() {
        let yaml = "shape: blob\ncentre: [0, 0]\ndiameter: 0.12\nvolume: 1.5e-4\nroughness: 0.3\n";
        let a = DoughSheet::from_config(&config(&format!("{yaml}seed: 3\n"))).unwrap();
        let b = DoughSheet::from_config(&config(&format!("{yaml}seed: 3\n"))).unwrap();
        let c = DoughSheet::from_config(&config(&format!("{yaml}seed: 4\n"))).unwrap();
        assert_eq!(a.thickness_map().values, b.thickness_map().values);
        assert_ne!(a.thickness_map().values, c.thickness_map().values);
        assert!((a.volume() - 1.5e-4).abs() < 1e-12);
        let o = a.outline(1e-4).unwrap();
        assert!(
            o.major_diameter / o.minor_diameter > 1.05,
            "not irregular: {o:?}"
        );
    }

    #[test]
    fn bad_config_is_refused_before_building() {
        let e = DoughSheet::from_config(&config(
            "shape: disc\ncentre: [0, 0]\ndiameter: 0.6\nthickness: 0.003\n",
        ))
        .unwrap_err();
        assert!(e.to_string().contains("dough.diameter"), "{e}");
    }
}
