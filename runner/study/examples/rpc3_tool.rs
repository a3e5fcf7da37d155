//! Converts between RPC III files and a plain tab-separated text form, so tests in other
//! languages (tests/python/test_rpc3_interop.py) can drive our reader and writer.
//!
//! Text form: line 1 `dt<TAB>value`, line 2 channel names, line 3 units, then one row per
//! sample; reals in shortest round-trip notation, so values cross exactly.
//!
//! `rpc3_tool write in.tsv out.rsp [options]` prints the write report as
//! `report<TAB>key<TAB>value` and `channel<TAB>n<TAB>name<TAB>scale<TAB>peak<TAB>max_abs_error<TAB>rms_error` lines;
//! `rpc3_tool read in.rsp out.tsv` prints `info<TAB>key<TAB>value` lines.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use runner_study::Error;
use runner_study::Result;
use runner_study::rpc3::{self, ByteOrder, DataType, TimeType, WriteOptions};
use runner_study::time_history::{Channel, TimeHistory};

#[derive(Parser)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Writes a text time history as an RPC III file.
    Write {
        input: PathBuf,
        output: PathBuf,
        #[arg(long, value_enum, default_value = "short-integer")]
        data_type: Type,
        #[arg(long)]
        big_endian: bool,
        #[arg(long, default_value_t = 1024)]
        pts_per_frame: usize,
        #[arg(long, default_value_t = 2)]
        frames_per_group: usize,
        /// DRIVE, RESPONSE, MULT_DRIVE or MULT_RESP; default from the extension.
        #[arg(long)]
        time_type: Option<String>,
    },
    /// Reads an RPC III file into the text form.
    Read { input: PathBuf, output: PathBuf },
}

#[derive(Clone, Copy, ValueEnum)]
enum Type {
    ShortInteger,
    FloatingPoint,
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Write { input, output, data_type, big_endian, pts_per_frame, frames_per_group, time_type } => {
            let time_type = time_type
                .map(|name| {
                    [TimeType::Drive, TimeType::Response, TimeType::MultDrive, TimeType::MultResp]
                        .into_iter()
                        .find(|t| t.header_name() == name)
                        .ok_or_else(|| Error::invalid(format!("--time-type {name}: unknown")))
                })
                .transpose()?;
            let options = WriteOptions {
                data_type: match data_type {
                    Type::ShortInteger => DataType::ShortInteger,
                    Type::FloatingPoint => DataType::FloatingPoint,
                },
                byte_order: if big_endian { ByteOrder::Big } else { ByteOrder::Little },
                pts_per_frame,
                frames_per_group,
                time_type,
                map: None,
            };
            let report = rpc3::write(&output, &read_text(&input)?, &options)?;
            println!("report\tframes\t{}", report.frames);
            println!("report\tgroups\t{}", report.groups);
            println!("report\tpadded_points\t{}", report.padded_points);
            println!("report\tbytes\t{}", report.bytes);
            for (i, c) in report.channels.iter().enumerate() {
                println!(
                    "channel\t{}\t{}\t{:?}\t{:?}\t{:?}\t{:?}",
                    i + 1,
                    c.name,
                    c.scale,
                    c.peak,
                    c.max_abs_error,
                    c.rms_error
                );
            }
            Ok(())
        }
        Command::Read { input, output } => {
            let (history, info) = rpc3::read_with_info(&input)?;
            write_text(&output, &history)?;
            println!("info\tdata_type\t{}", info.data_type.header_name());
            println!("info\tbyte_order\t{}", info.byte_order.header_name());
            println!("info\ttime_type\t{}", info.time_type.unwrap_or_default());
            println!("info\tpts_per_frame\t{}", info.pts_per_frame);
            println!("info\tpts_per_group\t{}", info.pts_per_group);
            println!("info\tframes\t{}", info.frames);
            for (i, c) in info.channels.iter().enumerate() {
                println!("info\tscale.{}\t{:?}", i + 1, c.scale);
                println!("info\tmap.{}\t{}", i + 1, c.map.map_or(String::new(), |m| m.to_string()));
            }
            Ok(())
        }
    }
}

fn read_text(path: &Path) -> Result<TimeHistory> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let bad = |line: usize, msg: &str| Error::Config {
        path: path.to_path_buf(),
        line: Some(line),
        column: None,
        message: msg.into(),
    };
    let mut lines = text.lines();
    let dt = lines
        .next()
        .and_then(|l| l.strip_prefix("dt\t"))
        .and_then(|v| v.parse::<f64>().ok())
        .ok_or_else(|| bad(1, "expected 'dt<TAB>value'"))?;
    let names: Vec<&str> = lines.next().ok_or_else(|| bad(2, "expected channel names"))?.split('\t').collect();
    let units: Vec<&str> = lines.next().ok_or_else(|| bad(3, "expected units"))?.split('\t').collect();
    if units.len() != names.len() {
        return Err(bad(3, "one unit per channel name"));
    }
    let mut data = vec![Vec::new(); names.len()];
    for (i, line) in lines.enumerate() {
        let values: Vec<&str> = line.split('\t').collect();
        if values.len() != names.len() {
            return Err(bad(i + 4, "one value per channel"));
        }
        for (column, value) in data.iter_mut().zip(values) {
            column.push(value.parse::<f64>().map_err(|_| bad(i + 4, "not a number"))?);
        }
    }
    let channels = names.iter().zip(&units).zip(data).map(|((n, u), d)| Channel::new(*n, *u, d)).collect();
    TimeHistory::new(dt, channels)
}

fn write_text(path: &Path, history: &TimeHistory) -> Result<()> {
    let mut text = format!("dt\t{:?}\n", history.dt);
    let join = |f: &dyn Fn(&Channel) -> String| history.channels.iter().map(f).collect::<Vec<_>>().join("\t");
    text += &(join(&|c| c.name.clone()) + "\n");
    text += &(join(&|c| c.unit.clone()) + "\n");
    for i in 0..history.len() {
        text += &(join(&|c| format!("{:?}", c.data[i])) + "\n");
    }
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}
