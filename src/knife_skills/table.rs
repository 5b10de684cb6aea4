//! The ablation's table: every run's record and the summaries computed from them (per food,
//! skill and method as in Table I and Fig. 9; per skill and method over all foods), as
//! `table.json` and `table.md`. A table is a function of its matrix and its runs in the
//! matrix's order, so shards merged give the bytes one run gives.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::trial::{RunRecord, CUT_IN_DEPTH, LINE_TOLERANCE, SHEAR_MAX_FRACTION, SHEAR_MIN_DEPTH};
use super::{paper, KnifeSkill, Shard, METHODS};
use sous_skills::generators::Method;

/// Version of the `table.json` layout.
pub const FORMAT: u32 = 1;

/// What a matrix was run on: tables merge only when all of it agrees.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MatrixInfo {
    /// Catalogue food names, in the table's order.
    pub foods: Vec<String>,
    /// Skill names (`cut_off`, `cut_in`, `shear`), in the table's order.
    pub skills: Vec<String>,
    /// Method labels (`p`, `f`, `cr`), in the table's order.
    pub methods: Vec<String>,
    /// Trials per food and skill, each run by every method.
    pub trials: u32,
    /// The matrix seed every trial's seed is derived from.
    pub seed: u64,
    /// The board's random placement: up to ± this many m along x and y.
    pub placement_m: f64,
    /// The board's random placement: up to ± this many degrees about z.
    pub placement_deg: f64,
    /// FNV-1a digest of the scene file, 16 hex digits, so that shards run from different
    /// inputs are not merged.
    pub scene_digest: String,
    /// FNV-1a digest of the skills' demonstration files (in the matrix's order) followed by
    /// `approach.csv`, 16 hex digits.
    pub demos_digest: String,
    /// What integrated the arm when it was not Rapier's multibody or the command chose it
    /// (`--integrator`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integrator: Option<String>,
}

/// One food × skill × method over its trials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CellSummary {
    /// Catalogue food name.
    pub food: String,
    /// Seed 000's id of the food (Fig. 6), if it is one of the paper's.
    pub food_id: Option<usize>,
    /// Skill name (`cut_off`, `cut_in`, `shear`).
    pub skill: String,
    /// Method label (`p`, `f`, `cr`).
    pub method: String,
    /// Runs in the cell.
    pub trials: u32,
    /// Runs among them that met every requirement of the skill (Fig. 9's count).
    pub successes: u32,
    /// Mean e_f over the trials (a run that never pressed counts 0).
    pub e_f: f64,
    /// Table I's value for the cell, where the paper gives one.
    pub paper_e_f: Option<f64>,
    /// Mean downward TCP speed while the blade is in the item, m/s, over the runs whose
    /// blade entered it; `None` when none did.
    pub cut_speed_mps: Option<f64>,
    /// Mean over the runs of their peak contact force, N.
    pub peak_force_n: f64,
    /// Mean over the runs of the work the tool did on the world, J.
    pub energy_j: f64,
}

/// One skill × method over all foods.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SkillSummary {
    /// Skill name (`cut_off`, `cut_in`, `shear`).
    pub skill: String,
    /// Method label (`p`, `f`, `cr`).
    pub method: String,
    /// Runs of this skill and method over all foods and trials.
    pub runs: u32,
    /// Fraction of those runs that succeeded, in [0, 1].
    pub success_rate: f64,
    /// Mean e_f over those runs (a run that never pressed counts 0).
    pub e_f: f64,
    /// Table I's mean over the paper's foods in this matrix, if any.
    pub paper_e_f: Option<f64>,
}

/// `table.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// The layout's version, [`FORMAT`]; tables of another are not merged.
    pub format: u32,
    /// What the matrix was run on.
    pub matrix: MatrixInfo,
    /// Set on a shard's partial table (`{"index": K, "count": N}`); a complete table has
    /// none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// One summary per skill × method over all foods (the table's first section), in the
    /// matrix's order; combinations without runs are left out.
    pub skills: Vec<SkillSummary>,
    /// One summary per food × skill × method (Table I and Fig. 9), in the matrix's order;
    /// combinations without runs are left out.
    pub cells: Vec<CellSummary>,
    /// Every run, in the matrix's order: food, skill, trial, method.
    pub runs: Vec<RunRecord>,
}

fn mean(xs: impl Iterator<Item = f64>) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for x in xs {
        sum += x;
        n += 1;
    }
    (n > 0).then(|| sum / n as f64)
}

impl Table {
    /// The table of `runs` (sorted here into the matrix's order).
    pub fn new(matrix: MatrixInfo, shard: Option<Shard>, mut runs: Vec<RunRecord>) -> Table {
        let rank =
            |list: &[String], s: &str| list.iter().position(|x| x == s).unwrap_or(usize::MAX);
        runs.sort_by_key(|r| {
            (
                rank(&matrix.foods, &r.food),
                rank(&matrix.skills, &r.skill),
                r.trial,
                rank(&matrix.methods, &r.method),
            )
        });
        let mut cells = Vec::new();
        for food in &matrix.foods {
            for skill in &matrix.skills {
                for method in &matrix.methods {
                    let these: Vec<&RunRecord> = runs
                        .iter()
                        .filter(|r| &r.food == food && &r.skill == skill && &r.method == method)
                        .collect();
                    if these.is_empty() {
                        continue;
                    }
                    let paper_e_f = match (KnifeSkill::parse(skill), Method::parse(method)) {
                        (Some(s), Some(m)) => paper::table_i(food, s, m),
                        _ => None,
                    };
                    cells.push(CellSummary {
                        food: food.clone(),
                        food_id: paper::food_id(food),
                        skill: skill.clone(),
                        method: method.clone(),
                        trials: these.len() as u32,
                        successes: these.iter().filter(|r| r.success).count() as u32,
                        e_f: mean(these.iter().map(|r| r.e_f.unwrap_or(0.0))).unwrap_or(0.0),
                        paper_e_f,
                        cut_speed_mps: mean(these.iter().filter_map(|r| r.cut_speed_mps)),
                        peak_force_n: mean(these.iter().map(|r| r.peak_force_n)).unwrap_or(0.0),
                        energy_j: mean(these.iter().map(|r| r.energy_j)).unwrap_or(0.0),
                    });
                }
            }
        }
        let mut skills = Vec::new();
        for skill in &matrix.skills {
            for method in &matrix.methods {
                let these: Vec<&RunRecord> = runs
                    .iter()
                    .filter(|r| &r.skill == skill && &r.method == method)
                    .collect();
                if these.is_empty() {
                    continue;
                }
                let paper_e_f = mean(
                    cells
                        .iter()
                        .filter(|c| &c.skill == skill && &c.method == method)
                        .filter_map(|c| c.paper_e_f),
                );
                skills.push(SkillSummary {
                    skill: skill.clone(),
                    method: method.clone(),
                    runs: these.len() as u32,
                    success_rate: these.iter().filter(|r| r.success).count() as f64
                        / these.len() as f64,
                    e_f: mean(these.iter().map(|r| r.e_f.unwrap_or(0.0))).unwrap_or(0.0),
                    paper_e_f,
                });
            }
        }
        Table {
            format: FORMAT,
            matrix,
            shard,
            skills,
            cells,
            runs,
        }
    }

    /// Merges shards' partial tables into the complete one: same matrix, every shard of one
    /// count present exactly once.
    pub fn merge(parts: Vec<(String, Table)>) -> Result<Table, String> {
        let Some((first_name, first)) = parts.first() else {
            return Err("nothing to merge".into());
        };
        let count = first
            .shard
            .ok_or_else(|| format!("{first_name} is a complete table, not a shard"))?
            .count;
        let mut seen: BTreeMap<u32, &str> = BTreeMap::new();
        for (name, t) in &parts {
            if t.format != FORMAT {
                return Err(format!(
                    "{name}: table format {} (this sous writes {FORMAT})",
                    t.format
                ));
            }
            if t.matrix != first.matrix {
                return Err(format!(
                    "{name} was run on another matrix than {first_name} (foods, skills, methods, \
                     trials, seed, placement, scene, demonstrations or integrator differ)"
                ));
            }
            let shard = t
                .shard
                .ok_or_else(|| format!("{name} is a complete table, not a shard"))?;
            if shard.count != count {
                return Err(format!(
                    "{name} is shard {}/{} but {first_name} is one of {count}",
                    shard.index, shard.count
                ));
            }
            if let Some(other) = seen.insert(shard.index, name) {
                return Err(format!(
                    "{name} and {other} are both shard {}/{count}",
                    shard.index
                ));
            }
        }
        let missing: Vec<String> = (1..=count)
            .filter(|k| !seen.contains_key(k))
            .map(|k| format!("{k}/{count}"))
            .collect();
        if !missing.is_empty() {
            return Err(format!("missing shards: {}", missing.join(", ")));
        }
        let matrix = first.matrix.clone();
        let runs = parts.into_iter().flat_map(|(_, t)| t.runs).collect();
        Ok(Table::new(matrix, None, runs))
    }

    /// `table.json`'s text: pretty-printed JSON ending in a newline.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        let mut s = serde_json::to_string_pretty(self)?;
        s.push('\n');
        Ok(s)
    }

    /// Reads `table.json`. Its floats read back to the bit (serde_json's exact float
    /// parsing), so summaries recomputed from read runs equal the written ones.
    pub fn read(path: &Path) -> Result<Table, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Table::from_json(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Parses `table.json`'s text (see [`Table::read`]).
    pub fn from_json(text: &str) -> Result<Table, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
    }

    fn skill_summary(&self, skill: &str, method: &str) -> Option<&SkillSummary> {
        self.skills
            .iter()
            .find(|s| s.skill == skill && s.method == method)
    }

    fn cell(&self, food: &str, skill: &str, method: &str) -> Option<&CellSummary> {
        self.cells
            .iter()
            .find(|c| c.food == food && c.skill == skill && c.method == method)
    }

    /// Whether, for `skill`, the three methods order p < f ≤ cr on `value` (`None` when the
    /// matrix lacks one of them).
    pub fn ordered(&self, skill: &str, value: impl Fn(&SkillSummary) -> f64) -> Option<bool> {
        let v: Option<Vec<f64>> = METHODS
            .iter()
            .map(|m| self.skill_summary(skill, m.as_str()).map(&value))
            .collect();
        let v = v?;
        Some(v[0] < v[1] && v[1] <= v[2])
    }

    /// `table.md`: the summaries in Table I's and Fig. 9's layout, the failures by cause, and
    /// where the figures disagree with the paper.
    pub fn markdown(&self) -> String {
        let m = &self.matrix;
        let mut s = String::new();
        let _ = writeln!(s, "# Knife-skill ablation (seed 000, Table I and Fig. 9)\n");
        let shard = self.shard.map_or(String::new(), |sh| {
            format!(" — shard {}/{} only", sh.index, sh.count)
        });
        let arm = m
            .integrator
            .as_deref()
            .map_or(String::new(), |i| format!("; arm integrated by `{i}`"));
        let _ = writeln!(
            s,
            "{} foods × {} skills × {} methods × {} trials = {} runs, seed {}; board placed at \
             random within ±{} cm and ±{}° per trial{arm}{shard}.\n",
            m.foods.len(),
            m.skills.len(),
            m.methods.len(),
            m.trials,
            self.runs.len(),
            m.seed,
            m.placement_m * 100.0,
            m.placement_deg
        );
        let _ = writeln!(s, "## Over all foods\n");
        let _ = writeln!(s, "| skill | method | mean e_f | paper | success |");
        let _ = writeln!(s, "|---|---|---:|---:|---:|");
        for x in &self.skills {
            let label = KnifeSkill::parse(&x.skill).map_or("", |k| k.paper_label());
            let _ = writeln!(
                s,
                "| {} {} | {} | {:.3} | {} | {:.0} % |",
                label,
                x.skill,
                x.method,
                x.e_f,
                x.paper_e_f.map_or("–".into(), |v| format!("{v:.3}")),
                x.success_rate * 100.0
            );
        }
        s.push('\n');
        for skill in &m.skills {
            let ef = self.ordered(skill, |x| x.e_f);
            let sr = self.ordered(skill, |x| x.success_rate);
            if let (Some(ef), Some(sr)) = (ef, sr) {
                let _ = writeln!(
                    s,
                    "- {skill}: p < f ≤ cr in mean e_f {}, in success rate {}",
                    if ef { "holds" } else { "does **not** hold" },
                    if sr { "holds" } else { "does **not** hold" }
                );
            }
        }
        s.push('\n');
        let header = |s: &mut String, title: &str| {
            let _ = writeln!(s, "## {title}\n");
            let _ = write!(s, "| method | skill |");
            for food in &m.foods {
                let id = paper::food_id(food).map_or(String::new(), |i| format!("id{i} "));
                let _ = write!(s, " {id}{food} |");
            }
            let _ = write!(s, "\n|---|---|");
            for _ in &m.foods {
                let _ = write!(s, "---:|");
            }
            s.push('\n');
        };
        header(
            &mut s,
            "Mean e_f per food (Table I; the paper's value in parentheses)",
        );
        for method in &m.methods {
            for skill in &m.skills {
                let _ = write!(s, "| {method} | {skill} |");
                for food in &m.foods {
                    let cell = self.cell(food, skill, method);
                    let text = cell.map_or("–".into(), |c| match c.paper_e_f {
                        Some(p) => format!("{:.3} ({p:.3})", c.e_f),
                        None => format!("{:.3}", c.e_f),
                    });
                    let _ = write!(s, " {text} |");
                }
                s.push('\n');
            }
        }
        s.push('\n');
        header(
            &mut s,
            &format!("Successes of {} trials per food (Fig. 9)", m.trials),
        );
        for method in &m.methods {
            for skill in &m.skills {
                let _ = write!(s, "| {method} | {skill} |");
                for food in &m.foods {
                    let text = self
                        .cell(food, skill, method)
                        .map_or("–".into(), |c| format!("{}/{}", c.successes, c.trials));
                    let _ = write!(s, " {text} |");
                }
                s.push('\n');
            }
        }
        s.push('\n');
        let _ = writeln!(s, "## Failures by cause\n");
        let mut causes: BTreeMap<(String, String), u32> = BTreeMap::new();
        for r in &self.runs {
            if let Some(f) = &r.failure {
                *causes.entry((r.method.clone(), cause(f))).or_default() += 1;
            }
        }
        if causes.is_empty() {
            let _ = writeln!(s, "None.");
        } else {
            let _ = writeln!(s, "| method | cause | runs |\n|---|---|---:|");
            for method in &m.methods {
                for ((mm, c), n) in &causes {
                    if mm == method {
                        let _ = writeln!(s, "| {mm} | {c} | {n} |");
                    }
                }
            }
        }
        s.push('\n');
        let _ = writeln!(s, "## Where this disagrees with the paper\n");
        let mut any = false;
        for skill in &m.skills {
            if self.ordered(skill, |x| x.e_f) == Some(false) {
                any = true;
                let _ = writeln!(s, "- {skill}: mean e_f does not order p < f ≤ cr.");
            }
            if self.ordered(skill, |x| x.success_rate) == Some(false) {
                any = true;
                let _ = writeln!(s, "- {skill}: success rate does not order p < f ≤ cr.");
            }
        }
        let low: Vec<String> = self
            .cells
            .iter()
            .filter(|c| c.method == "cr" && c.e_f < 0.9)
            .map(|c| format!("{} {} ({:.3})", c.food, c.skill, c.e_f))
            .collect();
        if !low.is_empty() {
            any = true;
            let _ = writeln!(
                s,
                "- cr-DMP e_f below the paper's 0.9 on {} of {} food/skill cells: {}.",
                low.len(),
                self.cells.iter().filter(|c| c.method == "cr").count(),
                low.join(", ")
            );
        }
        if !any {
            let _ = writeln!(
                s,
                "Nowhere: the orderings hold and cr-DMP e_f ≥ 0.9 everywhere."
            );
        }
        let _ = writeln!(
            s,
            "\n## What counts as a success\n\nNo safety stop, the `cut` node succeeded (ended \
             within its tolerance of the goal), the deepest cut within {:.0} mm of the \
             demonstration's entry line along the item, and: cut_off through to the board; \
             cut_in at least {:.0} % of the item's height deep and not through; shear at least \
             {:.0} mm deep, not through and at most {:.0} % of the height. e_f: cosine \
             similarity of the z force to the demonstration's over its cutting phase, after \
             shifting the run by the lag (±3 s) that best matches its z to the \
             demonstration's; a run with no force counts 0 in the means.",
            LINE_TOLERANCE * 1e3,
            CUT_IN_DEPTH * 100.0,
            SHEAR_MIN_DEPTH * 1e3,
            SHEAR_MAX_FRACTION * 100.0
        );
        s
    }
}

/// A failure's cause without its figures (`stopped: force_limit`, `not through`).
fn cause(failure: &str) -> String {
    let head = failure.split([':', '(']).take(2).collect::<Vec<_>>();
    match head.as_slice() {
        [a, b] if a.trim() == "stopped" || a.trim() == "cut" || a.trim() == "approach" => {
            let b = b.split_whitespace().next().unwrap_or("");
            format!("{}: {b}", a.trim())
        }
        [a, ..] => a.trim().to_string(),
        [] => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(food: &str, skill: &str, method: &str, trial: u32, ok: bool, e_f: f64) -> RunRecord {
        RunRecord {
            food: food.into(),
            skill: skill.into(),
            method: method.into(),
            trial,
            seed: 1,
            success: ok,
            failure: (!ok).then(|| "stopped: force_limit: contact force 20 N".into()),
            e_f: Some(e_f),
            lag_s: Some(0.0),
            cut_speed_mps: Some(0.005),
            peak_force_n: 10.0,
            energy_j: 0.1,
            depth_m: 0.01,
            height_m: 0.05,
            through: ok,
            line_error_m: Some(0.0),
            cut_time_s: 10.0,
            end_miss_xy_m: 0.0,
            end_above_m: 0.0,
        }
    }

    fn matrix() -> MatrixInfo {
        MatrixInfo {
            foods: vec!["apple".into(), "potato".into()],
            skills: vec!["cut_off".into()],
            methods: vec!["p".into(), "f".into(), "cr".into()],
            trials: 2,
            seed: 1,
            placement_m: 0.1,
            placement_deg: 20.0,
            scene_digest: "s".into(),
            demos_digest: "d".into(),
            integrator: None,
        }
    }

    fn runs() -> Vec<RunRecord> {
        let mut v = Vec::new();
        for food in ["apple", "potato"] {
            for trial in 0..2 {
                v.push(record(food, "cut_off", "p", trial, false, 0.7));
                v.push(record(food, "cut_off", "f", trial, trial == 0, 0.85));
                v.push(record(food, "cut_off", "cr", trial, true, 0.95));
            }
        }
        v
    }

    #[test]
    fn summaries_count_and_average_the_runs() {
        let t = Table::new(matrix(), None, runs());
        let cr = t.skill_summary("cut_off", "cr").expect("cr");
        assert_eq!(cr.runs, 4);
        assert!((cr.success_rate - 1.0).abs() < 1e-12);
        let f = t.skill_summary("cut_off", "f").expect("f");
        assert!((f.success_rate - 0.5).abs() < 1e-12);
        assert_eq!(t.ordered("cut_off", |x| x.e_f), Some(true));
        assert_eq!(t.ordered("cut_off", |x| x.success_rate), Some(true));
        let apple_p = t.cell("apple", "cut_off", "p").expect("cell");
        assert_eq!((apple_p.successes, apple_p.trials), (0, 2));
        assert_eq!(apple_p.paper_e_f, Some(0.860));
        assert_eq!(
            t.cell("potato", "cut_off", "p").and_then(|c| c.paper_e_f),
            None
        );
        let md = t.markdown();
        assert!(md.contains("0.700 (0.860)"), "{md}");
        assert!(md.contains("| p | stopped: force_limit | 4 |"), "{md}");
    }

    #[test]
    fn shards_merge_into_the_table_of_all_runs_whatever_their_order() {
        let all = runs();
        let whole = Table::new(matrix(), None, all.clone());
        let shard = |k: u32| {
            let part: Vec<RunRecord> = all
                .iter()
                .enumerate()
                .filter(|(i, _)| Shard { index: k, count: 3 }.holds(*i))
                .map(|(_, r)| r.clone())
                .collect();
            (
                format!("s{k}"),
                Table::new(matrix(), Some(Shard { index: k, count: 3 }), part),
            )
        };
        let merged = Table::merge(vec![shard(3), shard(1), shard(2)]).expect("merge");
        assert_eq!(
            merged.to_json().ok(),
            whole.to_json().ok(),
            "merged shards differ"
        );
        assert!(whole.to_json().is_ok_and(|j| j.len() > 100));
        // Missing, doubled and foreign shards are refused.
        assert!(Table::merge(vec![shard(1), shard(2)])
            .unwrap_err()
            .contains("missing shards: 3/3"));
        assert!(Table::merge(vec![shard(1), shard(1), shard(3)])
            .unwrap_err()
            .contains("both shard 1/3"));
        let mut other = shard(2);
        other.1.matrix.seed = 9;
        assert!(Table::merge(vec![shard(1), other, shard(3)])
            .unwrap_err()
            .contains("another matrix"));
        assert!(Table::merge(vec![("w".into(), whole)])
            .unwrap_err()
            .contains("complete table"));
    }
}
