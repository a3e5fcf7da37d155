//! Self-contained HTML reports of a run: configuration, tables, figures and versions.

mod html;

pub use html::{Block, Report};
