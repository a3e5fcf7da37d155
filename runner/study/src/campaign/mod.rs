//! Campaigns: many studies from one YAML file, run in parallel on this machine or in shards on
//! a Slurm cluster, with population statistics over target and FRF realisations.
//!
//! - [`description`]: the campaign file, checked as the rig file is (errors name file and line);
//! - [`cells`]: its expansion into cells, one study each with a key naming every input;
//! - [`pool`]: the worker pool ([`cell_study`] runs one cell through `study::execute`), the
//!   journal of results ([`table`]) that makes a killed campaign resumable, [`progress`];
//! - [`stats`], [`figures`], [`report`]: Wilson intervals, runs to tolerance, error bands, HTML;
//! - [`shard`], [`collect`], [`sbatch`]: scale-out as a Slurm array job and the merge after it.

pub mod cell_study;
pub mod cells;
pub mod collect;
pub mod description;
pub mod figures;
pub mod method_spec;
pub mod out_dir;
pub mod pool;
pub mod progress;
pub mod report;
pub mod sbatch;
pub mod shard;
pub mod stats;
pub mod table;

pub use cells::{Campaign, Cell, CellTarget};
pub use collect::{Collected, collect};
pub use pool::{RunOptions, RunSummary, run};
pub use report::write_report;
pub use sbatch::sbatch_script;
pub use shard::Shard;
pub use table::{RESULTS_FILE, Row, read_rows};
