//! `sous materials calibrate`: measures the reference presses `probe_material` classifies
//! against, one catalogue food at a time on the simulated arm, and writes them as the YAML
//! table the node reads (`trees/materials/probe_reference.yaml` ships one made this way).

use std::path::PathBuf;

use sous_perception::camera::Camera;
use sous_perception::item::{locate_item_in_frame, ItemSearch};
use sous_perception::pipeline::VisionPipeline;
use sous_sim::calibrate::{reference_press, Press};
use sous_sim::demo::BoardCell;
use sous_sim::food::{catalogue, SizeOverride};
use sous_sim::Scene;

use super::{CliResult, Outcome};

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub command: MaterialsCommand,
}

#[derive(clap::Subcommand)]
pub enum MaterialsCommand {
    /// Measure the knife press on catalogue foods and write the reference table.
    Calibrate {
        /// A knife scene with a board (the item is laid on it).
        #[arg(long, default_value = "trees/scenes/arm_knife.yaml")]
        scene: PathBuf,
        /// Foods to measure, comma-separated (default: every catalogue food).
        #[arg(long, value_delimiter = ',')]
        foods: Vec<String>,
        /// Press items of this size instead of the catalogue's, as a scene's `items:` entry
        /// gives it, e.g. `{ radius: 0.025 }` (m). The table may hold rows of one material at
        /// several sizes: the press names the material of the nearest row.
        #[arg(long, value_parser = parse_size)]
        size: Option<SizeOverride>,
        /// Indentation after contact, m (the tree's `probe_material` depth).
        #[arg(long, default_value_t = Press::default().depth)]
        depth: f64,
        /// Probe speed, m/s (the tree's `probe_material` speed).
        #[arg(long, default_value_t = Press::default().speed)]
        speed: f64,
        /// Output file (default: stdout).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

pub fn run(args: &Args) -> CliResult {
    let MaterialsCommand::Calibrate {
        scene,
        foods,
        size,
        depth,
        speed,
        output,
    } = &args.command;
    let base = Scene::load(scene)?;
    let foods: Vec<String> = if foods.is_empty() {
        catalogue::CATALOGUE
            .iter()
            .map(|e| e.material.name.to_string())
            .collect()
    } else {
        foods.clone()
    };
    let press = Press {
        depth: *depth,
        speed: *speed,
        ..Press::default()
    };
    let mut text = format!(
        "# Reference knife presses for `probe_material`'s classifier, per metre of edge in contact:\n\
         # {} mm past contact (a force of {} N) at {} mm/s on one catalogue item of each food,\n\
         # laid across the blade of `{}`.\n\
         # Made by `sous materials calibrate`; re-measure for another knife or other foods.\n\
         # width, section: the item pressed (the edge across it, m; its top flat or round),\n\
         # from which a press on an item of another width is predicted.\n\
         # reference_hardness_w: seed 000's w of the catalogue food (N), whose firmness level\n\
         # `lookup_policy` reads.\n\
         # colour: the item as `locate_item` sees it in the scene's camera (RGB, 0-255).\n\
         depth: {depth}\nspeed: {speed}\nthreshold: {}\nmaterials:\n",
        depth * 1e3,
        press.threshold,
        speed * 1e3,
        scene.display(),
        press.threshold
    );
    let pipeline = VisionPipeline::new()?;
    let mut failed = 0;
    for (i, food) in foods.iter().enumerate() {
        eprintln!("[{}/{}] {food}", i + 1, foods.len());
        match reference_press(base.clone(), food, *size, press).and_then(|r| {
            seen_colour(base.clone(), food, *size, &pipeline).map(|colour| (r, colour))
        }) {
            Ok((r, colour)) => {
                text.push_str(&format!(
                    "  - {{ material: {}, stiffness_per_m: {:.4e}, hardness_per_m: {:.4e}",
                    r.material, r.stiffness_per_m, r.hardness_per_m
                ));
                if let Some(w) = r.reference_hardness_w {
                    text.push_str(&format!(", reference_hardness_w: {w:.4e}"));
                }
                if let (Some(w), Some(section)) = (r.width, r.section) {
                    text.push_str(&format!(", width: {w:.4e}, section: {}", section.as_str()));
                }
                let [r, g, b] = colour;
                text.push_str(&format!(", colour: [{r:.0}, {g:.0}, {b:.0}]"));
                text.push_str(" }");
                if let Some(s) = size {
                    text.push_str(&format!("  # size {}", size_text(s)));
                }
                text.push('\n');
            }
            Err(e) => {
                eprintln!("error: {e}");
                failed += 1;
            }
        }
    }
    match output {
        Some(path) => std::fs::write(path, text)?,
        None => print!("{text}"),
    }
    Ok(if failed == 0 {
        Outcome::Ok
    } else {
        Outcome::Failed
    })
}

/// Where the item lies on the board for its colour to be seen (board frame, m): where the
/// slicing scenes lay theirs, clear of the board's marker at board x = +0.10, which the
/// press's place would cover with a long item.
const SEEN_AT: [f64; 2] = [-0.05, 0.0];

/// The colour `locate_item` sees the item in: one frame of the scene's camera over the
/// press's cell, the item moved clear of the board's marker, before the arm moves.
fn seen_colour(
    scene: Scene,
    food: &str,
    size: Option<SizeOverride>,
    pipeline: &VisionPipeline,
) -> Result<[f64; 3], String> {
    let mut cell = BoardCell::sized(scene, food, SEEN_AT, size)?.cell;
    let frame = cell.capture().map_err(|e| e.to_string())?;
    let layout = cell.workspace();
    let id = layout.board_marker_id;
    let side = layout
        .marker_side_of(id)
        .ok_or("the scene's workspace layout has no board marker")?;
    let markers = pipeline.detect(&frame.image).map_err(|e| e.to_string())?;
    let (item, _) = locate_item_in_frame(
        &frame.image,
        &markers,
        &layout,
        &frame.intrinsics,
        (id, side),
        &ItemSearch::default(),
    )
    .map_err(|e| format!("the camera does not see the {food}: {e}"))?;
    Ok(item.colour)
}

/// `--size`: a YAML map of `SizeOverride`'s fields.
fn parse_size(text: &str) -> Result<SizeOverride, String> {
    serde_yaml::from_str(text).map_err(|e| {
        format!("{e}; write a map of length, width, height or radius in metres, e.g. '{{ radius: 0.025 }}'")
    })
}

/// The overridden fields, as `--size` takes them.
fn size_text(s: &SizeOverride) -> String {
    let fields: Vec<String> = [
        ("length", s.length),
        ("width", s.width),
        ("height", s.height),
        ("radius", s.radius),
    ]
    .iter()
    .filter_map(|(k, v)| v.map(|v| format!("{k}: {v}")))
    .collect();
    format!("{{ {} }}", fields.join(", "))
}
