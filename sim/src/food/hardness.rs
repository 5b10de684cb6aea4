//! Seed 000's reference hardness w measured on the simulated arm: a cell with the 1 cm
//! flat-disc probe and one catalogue item on the board; the arm moves over the item, descends
//! until the F/T sensor feels contact, presses 5 mm under Cartesian impedance control and
//! reads the F/T sensor — a texture analyser's "force at distance" test done by the robot.

use nalgebra::{Isometry3, Translation3, Vector3};
use sous_skills::Gains;

use super::{CuttingBoard, ItemConfig};
use crate::contact::ToolShape;
use crate::scene::Scene;
use crate::{Cell, CONTROL_DT};

/// Why a hardness measurement gave no value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HardnessError {
    /// The scene's tool is not `disc_probe`.
    #[error("the scene's tool is not a disc probe (`tool: {{ disc_probe: … }}`)")]
    NotADiscProbe,
    /// The scene has no `board:`.
    #[error("the scene has no board to put the item on")]
    NoBoard,
    /// The item or the cell could not be built (unknown food, bad scene).
    #[error("cannot build the probe cell: {0}")]
    Cell(String),
    /// The safety layer stopped the arm (its reason).
    #[error("the arm stopped: {0}")]
    Stopped(String),
    /// The probe descended its whole travel without the F/T sensor reading contact.
    #[error("no contact within {travel_mm:.1} mm below the start ({food})")]
    NoContact {
        /// The food probed.
        food: String,
        /// How far the setpoint descended from the start, mm.
        travel_mm: f64,
    },
    /// The depth did not hold within `depth_tolerance` before the procedure's timeout.
    #[error(
        "the arm could not hold {depth_mm:.2} mm in {food} (reached {reached_mm:.2} mm at \
         {force:.1} N after {seconds:.1} s)"
    )]
    NotSettled {
        /// The food probed.
        food: String,
        /// Target indentation, mm.
        depth_mm: f64,
        /// Indentation reached, mm.
        reached_mm: f64,
        /// F/T force along the board normal then, N.
        force: f64,
        /// Simulated time since the cell's start, s.
        seconds: f64,
    },
}

/// One measurement: seed 000's w and how it was obtained. SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct HardnessMeasurement {
    /// The catalogue food measured.
    pub food: String,
    /// Mean F/T force along the board normal over the hold at the pressing depth (N).
    pub w: f64,
    /// Indentation held while the force was averaged (m).
    pub depth: f64,
    /// Height of first contact above the board, toe-compensated (m).
    pub contact_height: f64,
    /// Slope of force against indentation over the toe fit (N/m).
    pub initial_stiffness: f64,
    /// Simulated time the whole measurement took, from the cell's start (s).
    pub sim_time: f64,
}

/// How the probe presses. Assumptions of the measurement procedure, not of the food.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeProcedure {
    /// Indentation at which the force is read, m (seed 000: 5 mm).
    pub depth: f64,
    /// Start this far above the item's nominal top, m.
    pub clearance: f64,
    /// Time to move from the arm's start over the item, s.
    pub move_time: f64,
    /// Setpoint speed while seeking contact, m/s (slow: the contact point is read while
    /// the F/T filter lags by 1/(2π f_c) ≈ 5 ms, i.e. 20 µm at 4 mm/s, 0.4 % of 5 mm).
    pub seek_speed: f64,
    /// Filtered force that counts as contact, N (3 σ of the filtered noise is ≈ 0.05 N).
    pub trigger: f64,
    /// Forces up to this are the toe: a line through them back to zero force gives the
    /// contact height (toe compensation, as ASTM D695 does for compression curves), N.
    pub toe_end: f64,
    /// Proportional gain from depth error to setpoint speed, 1/s.
    /// The press must not overshoot: a crushed dent backed off to the depth unloads
    /// elastically and reads low (8/s and 8 mm/s read potato 3 % low, kiwi 10 %).
    pub depth_gain: f64,
    /// Cap on that setpoint speed, m/s.
    pub max_speed: f64,
    /// The depth counts as held within this of its target, m…
    pub depth_tolerance: f64,
    /// …for this long, then the force is averaged over `average_time`, s.
    pub settle_time: f64,
    /// Time the force is averaged over once the depth has settled, s.
    pub average_time: f64,
    /// Give up after this much simulated time, s.
    pub timeout: f64,
    /// Impedance gains while probing: stiff along z so that 100 N take ≈ 2 cm of setpoint.
    pub gains: Gains,
}

impl Default for ProbeProcedure {
    /// Seed 000's 5 mm depth, a 4 mm/s seek, 0.1 N trigger and a 20 s timeout.
    fn default() -> Self {
        ProbeProcedure {
            depth: super::FlatPunch::SEED_000_DEPTH,
            clearance: 0.003,
            move_time: 2.0,
            seek_speed: 0.004,
            trigger: 0.1,
            toe_end: 0.4,
            depth_gain: 4.0,
            max_speed: 0.005,
            depth_tolerance: 5e-6,
            settle_time: 0.1,
            average_time: 0.05,
            timeout: 20.0,
            gains: Gains {
                translational: Vector3::new(3000.0, 3000.0, 5000.0),
                rotational: Vector3::repeat(60.0),
                damping_ratio: 1.0,
                nullspace: 2.0,
            },
        }
    }
}

/// Least-squares line z = z0 + s·F through the toe samples (F, z); returns (z0, s).
fn toe_line(samples: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = samples.len() as f64;
    if samples.len() < 3 {
        return None;
    }
    let (mf, mz) = samples
        .iter()
        .fold((0.0, 0.0), |(a, b), (f, z)| (a + f / n, b + z / n));
    let (sff, sfz) = samples.iter().fold((0.0, 0.0), |(a, b), (f, z)| {
        (a + (f - mf) * (f - mf), b + (f - mf) * (z - mz))
    });
    (sff > 0.0).then(|| {
        let slope = sfz / sff;
        (mz - slope * mf, slope)
    })
}

/// Measures seed 000's hardness w of catalogue `food` with the default procedure: see
/// [`measure_hardness_with`].
pub fn measure_hardness(scene: &Scene, food: &str) -> Result<HardnessMeasurement, HardnessError> {
    measure_hardness_with(scene, food, &ProbeProcedure::default())
}

/// Builds the cell of `scene` (its tool must be a disc probe; its disturbances are dropped,
/// the board holds still) with one `food` item of catalogue size at the board's centre,
/// moves the probe over the item's top, descends until the F/T sensor reads contact, fits
/// the toe to find where contact began, presses on to `procedure.depth` below it while
/// steering the impedance setpoint from the measured depth, holds, and returns the mean
/// F/T force. Everything the arm knows comes from its joint encoders and the F/T sensor;
/// the item's nominal height only places the start above it.
pub fn measure_hardness_with(
    scene: &Scene,
    food: &str,
    procedure: &ProbeProcedure,
) -> Result<HardnessMeasurement, HardnessError> {
    let p = procedure;
    if !matches!(scene.tool.shape(), ToolShape::DiscProbe { .. }) {
        return Err(HardnessError::NotADiscProbe);
    }
    let mut scene = scene.clone();
    scene.disturbances.clear();
    let board_config = scene.board.ok_or(HardnessError::NoBoard)?;
    let item = ItemConfig {
        food: food.to_string(),
        position: [0.0, 0.0],
        yaw: 0.0,
        size: None,
        material: None,
    };
    let board_pose = board_config.pose.isometry();
    let board = CuttingBoard::from_config(
        board_pose,
        [board_config.size[0], board_config.size[1]],
        &[item],
    )
    .map_err(|e| HardnessError::Cell(e.to_string()))?;
    let height = board.items().first().map_or(0.0, |i| i.shape.height());
    let item_pose = board.item_pose(0).unwrap_or(board_pose);
    let mut cell = Cell::builder(scene)
        .contact_model(board)
        .build()
        .map_err(|e| HardnessError::Cell(e.to_string()))?;
    let normal = item_pose.rotation * Vector3::z();
    let top = item_pose.translation.vector + normal * height;

    let start = cell.state().tcp;
    let above = top + normal * p.clearance;
    let stopped = |cell: &Cell| cell.stop_reason().map(|r| HardnessError::Stopped(r.into()));
    let setpoint = |z: &Vector3<f64>| Isometry3::from_parts(Translation3::from(*z), start.rotation);

    // Over the item: a minimum-jerk line at constant orientation. Near the board the
    // safety layer slows the setpoint's descent (`limits.approach_speed`), so wait until
    // the setpoint it lets through is there, then let the arm settle.
    let moves = (p.move_time / CONTROL_DT).round() as usize;
    let settle_steps = (p.settle_time / CONTROL_DT).round() as usize;
    let mut arrived = 0usize;
    for n in 1.. {
        let s = (n as f64 / moves as f64).min(1.0);
        let blend = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
        let at = start.translation.vector + (above - start.translation.vector) * blend;
        cell.hold_pose(setpoint(&at), p.gains);
        cell.step();
        if let Some(e) = stopped(&cell) {
            return Err(e);
        }
        if n >= moves && (cell.setpoint().pose.translation.vector - above).norm() < 1e-5 {
            arrived += 1;
            if arrived > 2 * settle_steps {
                break;
            }
        }
        if sous_engine::World::time(&cell) > p.timeout {
            return Err(HardnessError::Stopped(
                "the arm did not reach the start above the item".into(),
            ));
        }
    }

    // Force along the normal, as the F/T sensor reads it; depth from the encoders' TCP.
    let force = |cell: &Cell| cell.state().wrench.fixed_rows::<3>(0).dot(&normal);
    let tcp_height = |cell: &Cell| cell.state().tcp.translation.vector.dot(&normal);
    let mut target = above;
    let mut toe: Vec<(f64, f64)> = Vec::with_capacity(256);
    let max_travel = p.clearance + p.depth + 0.01;
    let mut travel = 0.0;
    // Seek, recording the toe from the first reading over the trigger.
    let (contact_height, initial_stiffness) = loop {
        travel += p.seek_speed * CONTROL_DT;
        target -= normal * (p.seek_speed * CONTROL_DT);
        cell.hold_pose(setpoint(&target), p.gains);
        cell.step();
        if let Some(e) = stopped(&cell) {
            return Err(e);
        }
        let f = force(&cell);
        if f > p.trigger || !toe.is_empty() {
            toe.push((f, tcp_height(&cell)));
        }
        if f > p.toe_end && toe.len() >= 3 {
            let fit: Vec<(f64, f64)> = toe
                .iter()
                .copied()
                .filter(|(f, _)| *f <= p.toe_end)
                .collect();
            let fit = if fit.len() >= 3 { fit } else { toe.clone() };
            if let Some((z0, slope)) = toe_line(&fit) {
                break (
                    z0,
                    if slope < 0.0 {
                        -1.0 / slope
                    } else {
                        f64::INFINITY
                    },
                );
            }
        }
        if travel > max_travel {
            return Err(HardnessError::NoContact {
                food: food.into(),
                travel_mm: travel * 1e3,
            });
        }
    };

    // Press to the depth, steering the setpoint from the measured depth; hold; average.
    let (mut settled, mut sum, mut count) = (0usize, 0.0, 0usize);
    let average_steps = ((p.average_time / CONTROL_DT).round() as usize).max(1);
    loop {
        let depth = contact_height - tcp_height(&cell);
        let error = p.depth - depth;
        let speed = (p.depth_gain * error).clamp(-p.max_speed, p.max_speed);
        target -= normal * (speed * CONTROL_DT);
        cell.hold_pose(setpoint(&target), p.gains);
        cell.step();
        if let Some(e) = stopped(&cell) {
            return Err(e);
        }
        let depth = contact_height - tcp_height(&cell);
        if (p.depth - depth).abs() <= p.depth_tolerance {
            settled += 1;
        } else {
            settled = 0;
            sum = 0.0;
            count = 0;
        }
        if settled > settle_steps {
            sum += force(&cell);
            count += 1;
            if count >= average_steps {
                return Ok(HardnessMeasurement {
                    food: food.into(),
                    w: sum / count as f64,
                    depth,
                    contact_height: contact_height - board_pose.translation.vector.dot(&normal),
                    initial_stiffness,
                    sim_time: sous_engine::World::time(&cell),
                });
            }
        }
        let time = sous_engine::World::time(&cell);
        if time > p.timeout {
            return Err(HardnessError::NotSettled {
                food: food.into(),
                depth_mm: p.depth * 1e3,
                reached_mm: depth * 1e3,
                force: force(&cell),
                seconds: time,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::food::CATALOGUE;

    fn probe_scene() -> Scene {
        Scene::from_yaml(
            include_str!("../../../trees/scenes/probe_disc.yaml"),
            "probe_disc.yaml",
        )
        .expect("probe scene")
    }

    #[test]
    fn the_toe_line_finds_where_force_began() {
        // F = 300 N/m × (0.05 − z): contact at 5 cm.
        let samples: Vec<(f64, f64)> = (1..10)
            .map(|i| {
                let z = 0.05 - 1e-4 * i as f64;
                (300.0 * (0.05 - z), z)
            })
            .collect();
        let (z0, slope) = toe_line(&samples).unwrap();
        assert!((z0 - 0.05).abs() < 1e-12 && (slope + 1.0 / 300.0).abs() < 1e-12);
        assert!(toe_line(&samples[..2]).is_none());
    }

    #[test]
    fn a_knife_scene_or_a_scene_without_board_is_refused() {
        let knife = Scene::from_yaml(
            include_str!("../../../trees/scenes/arm_knife.yaml"),
            "arm_knife.yaml",
        )
        .unwrap();
        assert_eq!(
            measure_hardness(&knife, "apple"),
            Err(HardnessError::NotADiscProbe)
        );
        let mut bare = probe_scene();
        bare.board = None;
        assert_eq!(
            measure_hardness(&bare, "apple"),
            Err(HardnessError::NoBoard)
        );
        let e = measure_hardness(&probe_scene(), "durian").unwrap_err();
        assert!(e.to_string().contains("unknown food `durian`"), "{e}");
    }

    /// Relative tolerance of measured against formula w, and an absolute floor for the
    /// softest foods (the F/T noise after averaging and the toe fit's residue).
    const REL: f64 = 0.02;
    const ABS: f64 = 0.03;

    #[test]
    fn measured_hardness_matches_the_formula_for_every_catalogue_food() {
        let scene = probe_scene();
        // One cell per food, independent: two threads halve the wall time.
        let half = CATALOGUE.len() / 2;
        let measured: Vec<_> = std::thread::scope(|s| {
            let run = |foods: &'static [crate::food::CatalogueEntry]| {
                let scene = &scene;
                s.spawn(move || {
                    foods
                        .iter()
                        .map(|e| (e, measure_hardness(scene, e.material.name)))
                        .collect::<Vec<_>>()
                })
            };
            let (a, b) = (run(&CATALOGUE[..half]), run(&CATALOGUE[half..]));
            let mut all = a.join().expect("thread");
            all.extend(b.join().expect("thread"));
            all
        });
        let mut failures = Vec::new();
        for (entry, result) in measured {
            let name = entry.material.name;
            let formula = entry.material.hardness_w();
            match result {
                Ok(m) => {
                    if (m.w - formula).abs() > REL * formula + ABS {
                        failures.push(format!(
                            "{name}: measured {:.3} N, formula {formula:.3} N",
                            m.w
                        ));
                    }
                    assert!((m.depth - 0.005).abs() <= 5e-6, "{name}: depth {}", m.depth);
                    let top = entry.shape.height();
                    assert!(
                        (m.contact_height - top).abs() < 1e-4,
                        "{name}: contact at {} m, top at {top} m",
                        m.contact_height
                    );
                }
                Err(e) => failures.push(format!("{name}: {e}")),
            }
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }

    /// The table for the lead's note: `cargo test -p sous-sim --lib hardness_table --
    /// --ignored --nocapture`.
    #[test]
    #[ignore = "prints a table; run by hand"]
    fn hardness_table() {
        let scene = probe_scene();
        println!("| food | w measured (N) | w formula (N) | difference | contact stiffness (N/m) | sim time (s) |");
        println!("|---|---|---|---|---|---|");
        for entry in CATALOGUE.iter() {
            let name = entry.material.name;
            let formula = entry.material.hardness_w();
            match measure_hardness(&scene, name) {
                Ok(m) => println!(
                    "| {name} | {:.2} | {formula:.2} | {:+.2} % | {:.0} | {:.2} |",
                    m.w,
                    100.0 * (m.w - formula) / formula,
                    m.initial_stiffness,
                    m.sim_time
                ),
                Err(e) => println!("| {name} | — ({e}) | {formula:.2} | | | |"),
            }
        }
    }
}
