//! Measured FRFs on disk: the spectra file a study or `runner frf` keeps for reuse, and the
//! FRF table (CSV) for other tools.

mod spectra_file;
mod table;

pub use spectra_file::{FrfProvenance, SPECTRA_FORMAT, SpectraChannel, read_spectra, write_spectra};
pub use table::write_csv;
