//! The skill library: DMPs fitted to the shipped demonstrations (`skills/demos/SKILL.csv`),
//! fitted once per process on first use and shared by every node that runs the skill.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use crate::demo::{Demonstration, TableError};
use crate::dmp::{DmpError, DmpModel, DmpState, FitOptions, Samples};

/// The columns a skill's DMP is fitted on: the TCP position and the measured force (its
/// trend guides the force compensation), plus the orientation quaternion.
pub const SKILL_COLUMNS: [&str; 6] = ["x", "y", "z", "fx", "fy", "fz"];

/// Why a skill could not be loaded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SkillError {
    /// The demonstration file could not be read or is malformed.
    #[error("skill `{skill}`: {source}")]
    Demo {
        /// The skill's name (its file stem).
        skill: String,
        /// What reading the demonstration said.
        source: TableError,
    },
    /// The demonstration was read but the DMP fit (or its nominal rollout) failed.
    #[error("skill `{skill}`: fitting its demonstration failed: {source}")]
    Fit {
        /// The skill's name (its file stem).
        skill: String,
        /// What the fit said.
        source: DmpError,
    },
}

/// A skill's DMP and what its demonstration tells about it.
#[derive(Debug)]
pub struct FittedSkill {
    /// The skill's name, its demonstration's file stem (`cut_off`).
    pub name: String,
    /// The DMP fitted on [`SKILL_COLUMNS`] and the orientation.
    pub model: Arc<DmpModel>,
    /// Demonstrated time of first contact t_s (force norm above `contact_threshold`), s.
    pub contact_time: Option<f64>,
    /// How far the demonstration descended from its start to that contact, m: where an
    /// item's top lies below a start placed as the demonstration's was above its item.
    pub contact_drop: Option<f64>,
    /// Range of the demonstrated x motion, m (the slicing stroke amplitude of seed 001).
    pub x_amplitude: f64,
    /// Demonstrated peak force norm, N.
    pub peak_force: f64,
    /// Net downward travel of the demonstrated z, m (start minus end; 0 for a lift).
    pub z_descent: f64,
    /// Fastest downward speed of the demonstrated z, m/s.
    pub peak_descent_speed: f64,
}

/// The force norm that marks contact in a demonstration, N (seed 000's ε).
const CONTACT_THRESHOLD: f64 = 0.5;

impl FittedSkill {
    /// Fits a skill's DMP to a demonstration.
    pub fn fit(
        name: &str,
        demo: &Demonstration,
        options: &FitOptions,
    ) -> Result<FittedSkill, DmpError> {
        let columns: Vec<(&str, &[f64])> =
            SKILL_COLUMNS.iter().map(|c| (*c, demo.column(c))).collect();
        let orientations = demo.orientations();
        let model = Arc::new(options.fit(&Samples {
            dt: demo.sample_period(),
            columns: &columns,
            orientation: Some(&orientations),
        })?);
        // Contact time and peak force from the DMP's own reproduction of the force profile:
        // smooth, and what the running skill will compare against.
        let nominal = DmpState::new(model.clone()).rollout(model.duration, model.sample_period)?;
        let force_norm = |p: &Vec<f64>| (p[3] * p[3] + p[4] * p[4] + p[5] * p[5]).sqrt();
        let contact_time = nominal
            .positions
            .iter()
            .position(|p| force_norm(p) > CONTACT_THRESHOLD)
            .map(|k| nominal.time[k]);
        let contact_drop = nominal
            .positions
            .iter()
            .find(|p| force_norm(p) > CONTACT_THRESHOLD)
            .zip(nominal.positions.first())
            .map(|(c, s)| s[2] - c[2]);
        let peak_force = nominal.positions.iter().map(force_norm).fold(0.0, f64::max);
        let zs: Vec<f64> = nominal.positions.iter().map(|p| p[2]).collect();
        let z_descent = (zs.first().unwrap_or(&0.0) - zs.last().unwrap_or(&0.0)).max(0.0);
        let peak_descent_speed = zs
            .windows(2)
            .map(|w| (w[0] - w[1]) / model.sample_period)
            .fold(0.0, f64::max);
        let xs = demo.column("x");
        let x_amplitude = xs.iter().cloned().fold(f64::MIN, f64::max)
            - xs.iter().cloned().fold(f64::MAX, f64::min);
        Ok(FittedSkill {
            name: name.to_string(),
            model,
            contact_time,
            contact_drop,
            x_amplitude,
            peak_force,
            z_descent,
            peak_descent_speed,
        })
    }
}

/// Fitted skills from one demonstrations directory, cached.
#[derive(Debug)]
pub struct SkillLibrary {
    dir: PathBuf,
    options: FitOptions,
    cache: Mutex<BTreeMap<String, Arc<FittedSkill>>>,
}

impl SkillLibrary {
    /// A library over the demonstrations `dir/SKILL.csv`, fitted with `options`; nothing is read
    /// until [`SkillLibrary::get`].
    pub fn new(dir: impl Into<PathBuf>, options: FitOptions) -> Self {
        SkillLibrary {
            dir: dir.into(),
            options,
            cache: Mutex::new(BTreeMap::new()),
        }
    }

    /// The library over the demonstrations shipped with this crate (`skills/demos/`).
    pub fn shipped() -> Arc<SkillLibrary> {
        static SHIPPED: OnceLock<Arc<SkillLibrary>> = OnceLock::new();
        SHIPPED
            .get_or_init(|| {
                Arc::new(SkillLibrary::new(
                    Self::shipped_dir(),
                    FitOptions::default(),
                ))
            })
            .clone()
    }

    /// `skills/demos/` of this crate.
    pub fn shipped_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("demos")
    }

    /// The demonstrations directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The skill `name` (`cut_off`), fitted from `DIR/name.csv` on first use.
    pub fn get(&self, name: &str) -> Result<Arc<FittedSkill>, SkillError> {
        if let Some(s) = self.cache.lock().ok().and_then(|c| c.get(name).cloned()) {
            return Ok(s);
        }
        let path = self.dir.join(format!("{name}.csv"));
        let demo = Demonstration::read(&path).map_err(|source| SkillError::Demo {
            skill: name.to_string(),
            source,
        })?;
        let skill = Arc::new(
            FittedSkill::fit(name, &demo, &self.options).map_err(|source| SkillError::Fit {
                skill: name.to_string(),
                source,
            })?,
        );
        if let Ok(mut cache) = self.cache.lock() {
            cache.insert(name.to_string(), skill.clone());
        }
        Ok(skill)
    }

    /// Puts an already fitted skill into the cache (tests, or skills fitted elsewhere).
    pub fn insert(&self, skill: FittedSkill) -> Arc<FittedSkill> {
        let skill = Arc::new(skill);
        if let Ok(mut cache) = self.cache.lock() {
            cache.insert(skill.name.clone(), skill.clone());
        }
        skill
    }
}
