//! The HTML report assembled from script calls (report::Report): headings, paragraphs, tables
//! (also printed to stdout, aligned), figures from SVG files in the output directory.

use std::sync::Arc;

use rhai::{Array, Dynamic, Engine, Map};

use super::call;
use crate::error::{Error, Result};
use crate::report::{Block, Report};
use crate::script::context::Context;

/// A table cell as text: numbers with 4 decimals (use `fmt(x, d)` for others), `()` as "-".
fn cell(d: &Dynamic) -> String {
    if let Ok(f) = d.as_float() {
        format!("{f:.4}")
    } else if d.is_unit() {
        "-".into()
    } else {
        d.to_string()
    }
}

fn row(function: &str, d: &Dynamic) -> Result<Vec<String>> {
    let a = d
        .clone()
        .into_array()
        .map_err(|t| Error::invalid(format!("{function}: each row must be an array of cells, got {t}")))?;
    Ok(a.iter().map(cell).collect())
}

/// Prints the table, columns aligned, and adds it to the report.
fn table(ctx: &Context, caption: &str, header: Array, rows: Array) -> Result<()> {
    let header: Vec<String> = header.iter().map(cell).collect();
    let rows: Vec<Vec<String>> = rows.iter().map(|r| row("table", r)).collect::<Result<_>>()?;
    if let Some(r) = rows.iter().find(|r| r.len() != header.len()) {
        return Err(Error::invalid(format!(
            "table '{caption}': a row has {} cells, the header {}",
            r.len(),
            header.len()
        )));
    }
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in &rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &[String]| {
        cells
            .iter()
            .zip(&width)
            .enumerate()
            .map(|(i, (c, w))| if i == 0 { format!("{c:<w$}") } else { format!("{c:>w$}") })
            .collect::<Vec<_>>()
            .join("  ")
    };
    ctx.print(&format!("\n{caption}"));
    ctx.print(&line(&header));
    for r in &rows {
        ctx.print(&line(r));
    }
    ctx.push_block(Block::Table { caption: caption.to_owned(), header, rows });
    Ok(())
}

fn figure(ctx: &Context, caption: &str, file: &str) -> Result<()> {
    let path = ctx.out_path(file)?;
    let svg = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    ctx.push_block(Block::Figure { caption: caption.to_owned(), svg });
    Ok(())
}

fn write_report(ctx: &Context, title: &str) -> Result<String> {
    let mut report = Report::new(title);
    for b in ctx.blocks.lock().expect("not poisoned").iter() {
        report.push(b.clone());
    }
    if let Some((name, guid)) = ctx.fmu.lock().expect("not poisoned").as_ref() {
        report.versions(name, guid);
    }
    Ok(report.write(&ctx.out_dir)?.display().to_string())
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    let c = ctx.clone();
    engine.register_fn("heading", move |text: &str| {
        c.print(&format!("\n== {text} =="));
        c.push_block(Block::Heading(text.to_owned()));
        c.api_returned();
    });
    let c = ctx.clone();
    engine.register_fn("paragraph", move |text: &str| {
        c.print(text);
        c.push_block(Block::Paragraph(text.to_owned()));
        c.api_returned();
    });
    let c = ctx.clone();
    engine.register_fn("settings", move |m: Map| {
        let kv: Vec<(String, String)> = m.iter().map(|(k, v)| (k.to_string(), cell(v))).collect();
        for (k, v) in &kv {
            c.print(&format!("  {k}: {v}"));
        }
        c.push_block(Block::KeyValues(kv));
        c.api_returned();
    });
    let c = ctx.clone();
    engine.register_fn("table", move |caption: &str, header: Array, rows: Array| {
        call(&c, || table(&c, caption, header, rows))
    });
    let c = ctx.clone();
    engine.register_fn("figure", move |caption: &str, file: &str| call(&c, || figure(&c, caption, file)));
    let c = ctx.clone();
    engine.register_fn("write_report", move |title: &str| call(&c, || write_report(&c, title)));
}
