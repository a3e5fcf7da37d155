//! An HTML report that needs nothing but itself: figures are inlined SVG, styles are inline.
//!
//! A small script marks on `<body>` how many figures there are and how many rendered with a
//! non-empty box, so a headless browser test can check the report as a reader would see it.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::fs_util::write_atomic;

/// One piece of a report, in reading order.
#[derive(Clone, Debug)]
pub enum Block {
    Heading(String),
    Paragraph(String),
    /// A two-column table of settings (configuration, versions, seeds).
    KeyValues(Vec<(String, String)>),
    Table {
        caption: String,
        header: Vec<String>,
        rows: Vec<Vec<String>>,
    },
    /// An SVG figure, inlined.
    Figure {
        caption: String,
        svg: String,
    },
}

#[derive(Clone, Debug)]
pub struct Report {
    title: String,
    blocks: Vec<Block>,
}

impl Report {
    pub fn new(title: impl Into<String>) -> Report {
        Report { title: title.into(), blocks: Vec::new() }
    }

    pub fn push(&mut self, block: Block) -> &mut Report {
        self.blocks.push(block);
        self
    }

    /// Adds an SVG file written by one of the `plot` functions.
    pub fn figure_from_file(&mut self, caption: impl Into<String>, svg_path: &Path) -> Result<&mut Report> {
        let svg = std::fs::read_to_string(svg_path).map_err(|e| Error::io(svg_path, e))?;
        Ok(self.push(Block::Figure { caption: caption.into(), svg }))
    }

    /// The versions every report carries: the runner's, and the FMU's name and GUID.
    pub fn versions(&mut self, fmu_name: &str, fmu_guid: &str) -> &mut Report {
        self.push(Block::Heading("Versions".into()));
        self.push(Block::KeyValues(vec![
            ("runner".into(), env!("CARGO_PKG_VERSION").into()),
            ("FMU model".into(), fmu_name.into()),
            ("FMU GUID".into(), fmu_guid.into()),
        ]))
    }

    pub fn render(&self) -> String {
        let mut h = String::new();
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n<style>{STYLE}</style></head>\n<body>\n<h1>{}</h1>\n",
            esc(&self.title),
            esc(&self.title)
        );
        for (i, b) in self.blocks.iter().enumerate() {
            match b {
                Block::Heading(t) => {
                    let _ = writeln!(h, "<h2>{}</h2>", esc(t));
                }
                Block::Paragraph(t) => {
                    let _ = writeln!(h, "<p>{}</p>", esc(t));
                }
                Block::KeyValues(kv) => {
                    let _ = writeln!(h, "<table class=\"kv\">");
                    for (k, v) in kv {
                        let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(v));
                    }
                    let _ = writeln!(h, "</table>");
                }
                Block::Table { caption, header, rows } => {
                    let _ = writeln!(h, "<table><caption>{}</caption><tr>", esc(caption));
                    for c in header {
                        let _ = write!(h, "<th>{}</th>", esc(c));
                    }
                    let _ = writeln!(h, "</tr>");
                    for r in rows {
                        let _ = write!(h, "<tr>");
                        for c in r {
                            let _ = write!(h, "<td>{}</td>", esc(c));
                        }
                        let _ = writeln!(h, "</tr>");
                    }
                    let _ = writeln!(h, "</table>");
                }
                Block::Figure { caption, svg } => {
                    let _ = writeln!(
                        h,
                        "<figure id=\"fig{}\">{}<figcaption>{}</figcaption></figure>",
                        i,
                        strip_prolog(svg),
                        esc(caption)
                    );
                }
            }
        }
        let _ = writeln!(h, "<script>{SCRIPT}</script>\n</body></html>");
        h
    }

    /// Writes `report.html` into `dir` atomically and returns its path.
    pub fn write(&self, dir: &Path) -> Result<PathBuf> {
        let path = dir.join("report.html");
        write_atomic(&path, self.render().as_bytes())?;
        Ok(path)
    }
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222}\
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}\
table.kv th{text-align:left}caption{font-weight:bold;text-align:left}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto}figcaption{font-style:italic}";

const SCRIPT: &str = "window.addEventListener('load',function(){\
var f=document.querySelectorAll('figure svg'),ok=0;\
for(var i=0;i<f.length;i++){var b=f[i].getBBox();if(b.width>0&&b.height>0&&f[i].querySelectorAll('*').length>10)ok++;}\
document.body.setAttribute('data-figures',f.length);document.body.setAttribute('data-figures-rendered',ok);});";

/// Drops the `<?xml ...?>` prolog so the SVG can sit inside HTML.
fn strip_prolog(svg: &str) -> &str {
    let s = svg.trim_start();
    match (s.starts_with("<?xml"), s.find("?>")) {
        (true, Some(end)) => s[end + 2..].trim_start(),
        _ => s,
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_every_block_and_escapes_text() {
        let mut r = Report::new("Study <1>");
        r.push(Block::Paragraph("a & b".into()))
            .push(Block::KeyValues(vec![("seed".into(), "7".into())]))
            .push(Block::Table {
                caption: "errors".into(),
                header: vec!["run".into(), "error %".into()],
                rows: vec![vec!["0".into(), "100".into()]],
            })
            .push(Block::Figure {
                caption: "fig".into(),
                svg: "<?xml version=\"1.0\"?>\n<svg width=\"10\"></svg>".into(),
            });
        r.versions("Duffing", "{abc}");
        let html = r.render();
        assert!(html.contains("<h1>Study &lt;1&gt;</h1>"));
        assert!(html.contains("<p>a &amp; b</p>"));
        assert!(html.contains("<tr><th>seed</th><td>7</td></tr>"));
        assert!(html.contains("<td>0</td><td>100</td>"));
        assert!(html.contains("<figure id=\"fig3\"><svg width=\"10\"></svg>"));
        assert!(!html.contains("<?xml"));
        assert!(html.contains("{abc}"));
    }
}
