//! A campaign file expanded into its cells: one study each, with a key that names every input
//! (the study's directory under `studies/` and its row in the results table). The rigs, their
//! parameters and the target files are checked here, before any study runs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::description::{CampaignFile, TargetAxis, config, line_of_key};
use super::method_spec::MethodSpec;
use crate::error::Result;
use runner_core::signal::Band;
use runner_rig::fmu::FmuFile;
use runner_rig::rig::{ResolvedRig, Rig, StartValue};

/// The paper's band, left out of the keys.
const PAPER_BAND: (f64, f64) = (0.1, 5.0);

/// A campaign ready to run: its cells in a fixed order.
#[derive(Clone, Debug)]
pub struct Campaign {
    pub path: PathBuf,
    pub name: String,
    pub file: CampaignFile,
    /// The rig file of each grid, loaded.
    pub rigs: Vec<Rig>,
    pub cells: Vec<Cell>,
}

/// One study of the campaign.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// Position in the campaign (shards split by it).
    pub index: usize,
    /// Unique; names the study's directory and its row.
    pub key: String,
    pub grid: usize,
    /// The rig file as the campaign writes it.
    pub rig_label: String,
    /// Start values set over the rig file's.
    pub parameters: Vec<(String, f64)>,
    pub target: CellTarget,
    pub method: MethodSpec,
    pub gain: f64,
    /// Noise rms over the target rms; 0 is none.
    pub noise: f64,
    pub frf_seed: Option<u64>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum CellTarget {
    /// The rig's response to white periodic noise (`runner target`).
    Generated { seed: u64, rms: f64, band: Band },
    /// A target file: the path to read and the path as written.
    File { path: PathBuf, label: String },
}

impl CellTarget {
    /// The target column of the results table.
    pub fn label(&self) -> String {
        match self {
            CellTarget::Generated { seed, .. } => format!("seed {seed}"),
            CellTarget::File { label, .. } => label.clone(),
        }
    }
}

impl Cell {
    /// The parameters as `kp=0.3;c=1` (the table's column).
    pub fn parameters_text(&self) -> String {
        self.parameters.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(";")
    }

    /// The rig file with this cell's parameters set.
    pub fn rig(&self, base: &Rig) -> Rig {
        let mut rig = base.clone();
        for (k, v) in &self.parameters {
            rig.config.parameters.insert(k.clone(), StartValue::Number(*v));
        }
        rig
    }
}

impl Campaign {
    /// Reads the campaign file and expands it; see the module documentation.
    pub fn load(path: &Path) -> Result<Campaign> {
        let text = std::fs::read_to_string(path).map_err(|e| crate::error::Error::io(path, e))?;
        let file = CampaignFile::parse(path, &text)?;
        let base = path.parent().unwrap_or(Path::new("."));
        let name = file
            .name
            .clone()
            .unwrap_or_else(|| path.file_stem().map_or("campaign".into(), |s| s.to_string_lossy().into_owned()));
        let mut rigs = Vec::new();
        let mut cells: Vec<Cell> = Vec::new();
        let mut seen: BTreeMap<String, usize> = BTreeMap::new();
        for (g, grid) in file.grids.iter().enumerate() {
            let line = line_of_key(&text, "rig", g);
            let at = |message: String| config(path, line, format!("grid {}: {message}", g + 1));
            let rig_path = base.join(&grid.rig);
            let rig = Rig::load(&rig_path).map_err(|e| at(format!("rig {}: {e}", grid.rig.display())))?;
            let rig_label = grid.rig.display().to_string();
            let stem = grid.rig.file_stem().map_or("rig".into(), |s| s.to_string_lossy().into_owned());
            let combos = parameter_combinations(&grid.parameters);
            // Unknown parameter names and values the FMU refuses are found here, not per study.
            let fmu = FmuFile::open(&rig.fmu_path).map_err(|e| at(format!("rig {}: {e}", grid.rig.display())))?;
            for combo in &combos {
                let mut probe = rig.clone();
                for (k, v) in combo {
                    probe.config.parameters.insert(k.clone(), StartValue::Number(*v));
                }
                ResolvedRig::new(&probe, fmu.description()).map_err(|e| at(format!("parameters: {e}")))?;
            }
            let axis = grid.target.axis().map_err(at)?;
            let targets: Vec<CellTarget> = match axis {
                TargetAxis::Generated { seeds, rms, band } => {
                    let band = Band::new(band.0, band.1).map_err(|e| at(format!("target.band: {e}")))?;
                    band.check_nyquist(rig.config.sample_rate).map_err(|e| at(format!("target.band: {e}")))?;
                    rms.iter()
                        .flat_map(|&rms| seeds.iter().map(move |&seed| CellTarget::Generated { seed, rms, band }))
                        .collect()
                }
                TargetAxis::Files(files) => files
                    .iter()
                    .map(|f| {
                        let p = base.join(f);
                        if p.is_file() {
                            Ok(CellTarget::File { path: p, label: f.display().to_string() })
                        } else {
                            Err(at(format!("target file {} does not exist (looked at {})", f.display(), p.display())))
                        }
                    })
                    .collect::<Result<_>>()?,
            };
            let frf_seeds: Vec<Option<u64>> = match &grid.frf_seed {
                Some(s) => s.to_vec().into_iter().map(Some).collect(),
                None => vec![None],
            };
            for combo in &combos {
                for method in grid.method.to_vec() {
                    for gain in grid.gain.to_vec() {
                        for noise in grid.noise.to_vec() {
                            for target in &targets {
                                for &frf_seed in &frf_seeds {
                                    let mut cell = Cell {
                                        index: cells.len(),
                                        key: String::new(),
                                        grid: g,
                                        rig_label: rig_label.clone(),
                                        parameters: combo.clone(),
                                        target: target.clone(),
                                        method: method.0,
                                        gain: gain.0,
                                        noise: noise.0,
                                        frf_seed,
                                    };
                                    cell.key = key(&stem, &cell);
                                    if let Some(other) = seen.insert(cell.key.clone(), g) {
                                        return Err(at(format!(
                                            "study {} is also in grid {}: every study may appear once",
                                            cell.key,
                                            other + 1
                                        )));
                                    }
                                    cells.push(cell);
                                }
                            }
                        }
                    }
                }
            }
            rigs.push(rig);
        }
        Ok(Campaign { path: path.to_owned(), name, file, rigs, cells })
    }

    /// The cells of shard `index` of `count`: every count-th cell from `index`.
    pub fn shard_cells(&self, shard: Option<super::Shard>) -> Vec<&Cell> {
        self.cells.iter().filter(|c| shard.is_none_or(|s| c.index % s.count == s.index)).collect()
    }
}

/// Every combination of the parameters' values, in the order written (names sorted).
fn parameter_combinations(parameters: &BTreeMap<String, super::description::Values<f64>>) -> Vec<Vec<(String, f64)>> {
    parameters.iter().fold(vec![Vec::new()], |combos, (name, values)| {
        combos
            .iter()
            .flat_map(|c| {
                values.to_vec().into_iter().map(move |v| {
                    let mut c = c.clone();
                    c.push((name.clone(), v));
                    c
                })
            })
            .collect()
    })
}

/// `text` with every character but ASCII letters, digits, `.` and `-` as `_`: keys are
/// directory names (an FMU variable may be called `a/b[1]`, a target file `road/a.csv`).
fn file_safe(text: &str) -> String {
    text.chars().map(|c| if c.is_ascii_alphanumeric() || c == '.' || c == '-' { c } else { '_' }).collect()
}

/// `duffing-kp0.3-conventional-gain0.5-rms1-seed7-frf1000`: every input, shortest exact numbers.
fn key(rig_stem: &str, cell: &Cell) -> String {
    let mut k = rig_stem.to_owned();
    for (name, v) in &cell.parameters {
        k += &format!("-{}{v}", file_safe(name));
    }
    k += &format!("-{}-gain{}", cell.method, cell.gain);
    if cell.noise > 0.0 {
        k += &format!("-noise{}", cell.noise);
    }
    match &cell.target {
        CellTarget::Generated { seed, rms, band } => {
            if (band.lo, band.hi) != PAPER_BAND {
                k += &format!("-band{}-{}", band.lo, band.hi);
            }
            k += &format!("-rms{rms}-seed{seed}");
        }
        CellTarget::File { label, .. } => k += &format!("-target_{}", file_safe(label)),
    }
    if let Some(s) = cell.frf_seed {
        k += &format!("-frf{s}");
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    use super::super::description::Values;

    #[test]
    fn parameter_grids_are_cartesian_in_name_order() {
        let mut p = BTreeMap::new();
        p.insert("kp".to_owned(), Values::Many(vec![0.3, 0.4]));
        p.insert("c".to_owned(), Values::One(1.0));
        let combos = parameter_combinations(&p);
        let shown: Vec<String> =
            combos.iter().map(|c| c.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(",")).collect();
        assert_eq!(shown, ["c=1,kp=0.3", "c=1,kp=0.4"]);
        assert_eq!(parameter_combinations(&BTreeMap::new()), vec![Vec::<(String, f64)>::new()]);
    }

    #[test]
    fn keys_name_every_input() {
        let cell = Cell {
            index: 0,
            key: String::new(),
            grid: 0,
            rig_label: "duffing.yaml".into(),
            parameters: vec![("kp".into(), 0.3)],
            target: CellTarget::Generated { seed: 7, rms: 1.0, band: Band { lo: 0.1, hi: 5.0 } },
            method: MethodSpec::plain(crate::study::Method::Conventional),
            gain: 0.5,
            noise: 0.05,
            frf_seed: Some(1000),
        };
        assert_eq!(key("duffing", &cell), "duffing-kp0.3-conventional-gain0.5-noise0.05-rms1-seed7-frf1000");
        let file = Cell {
            target: CellTarget::File { path: "x".into(), label: "road/a b.csv".into() },
            noise: 0.0,
            frf_seed: None,
            ..cell
        };
        assert_eq!(key("duffing", &file), "duffing-kp0.3-conventional-gain0.5-target_road_a_b.csv");
    }
}
