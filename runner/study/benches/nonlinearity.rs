//! Cost per sample of evaluating nonlinearity models over a vector, and of fitting them.
//! `cargo bench -p runner --bench nonlinearity`; criterion reports elements (samples) per second.

use std::path::PathBuf;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use runner_study::nonlinearity::{Model, fit};

const N: usize = 4096;

fn shipped(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scripts/nonlinearity").join(format!("{name}.rhai"))
}

fn record() -> Vec<f64> {
    (0..N).map(|i| 2.5 * (0.013 * i as f64).sin() + 0.3 * (0.41 * i as f64).cos()).collect()
}

fn models() -> Vec<(&'static str, Model, Vec<f64>)> {
    vec![
        ("cubic (q)", Model::load(shipped("cubic"), &[]).unwrap(), vec![0.02, -0.05, 0.03, 0.4]),
        (
            "polynomial 5 (basis)",
            Model::load(shipped("polynomial"), &[("degree", 5_i64.into())]).unwrap(),
            vec![0.01, 0.2, -0.03, 0.3, 0.02, -0.005],
        ),
        ("bilinear (q)", Model::load(shipped("bilinear"), &[]).unwrap(), vec![0.1, 0.8, 0.7]),
        ("tanh (q)", Model::load(shipped("tanh"), &[]).unwrap(), vec![0.3, 0.6]),
    ]
}

fn evaluate(c: &mut Criterion) {
    let y = record();
    let mut g = c.benchmark_group("q_vec");
    g.throughput(Throughput::Elements(N as u64));
    for (name, model, theta) in models() {
        g.bench_with_input(BenchmarkId::from_parameter(name), &y, |b, y| b.iter(|| model.q_vec(y, &theta).unwrap()));
    }
    g.finish();

    let mut g = c.benchmark_group("dq_vec");
    g.throughput(Throughput::Elements(N as u64));
    let numeric = Model::compile(
        "fn params() { #{ f_max: 0.1, y_s: 1.0 } }\nfn q(y, p) { p.f_max * tanh(y / p.y_s) }",
        "tanh-without-dq.rhai",
        &[],
    )
    .unwrap();
    let tanh = Model::load(shipped("tanh"), &[]).unwrap();
    g.bench_with_input(BenchmarkId::from_parameter("tanh, analytic dq"), &y, |b, y| {
        b.iter(|| tanh.dq_vec(y, &[0.3, 0.6]).unwrap())
    });
    g.bench_with_input(BenchmarkId::from_parameter("tanh, central difference"), &y, |b, y| {
        b.iter(|| numeric.dq_vec(y, &[0.3, 0.6]).unwrap())
    });
    g.finish();
}

/// What one rhai call costs by itself: the floor under every per-sample model evaluation.
fn call_overhead(c: &mut Criterion) {
    use rhai::{CallFnOptions, Dynamic, Engine, Map, Scope};
    let engine = Engine::new();
    let ast = engine.compile("fn id(y) { y }\nfn id_p(y, p) { y }").unwrap();
    let options = || CallFnOptions::new().eval_ast(false).rewind_scope(true);
    let mut map = Map::new();
    for k in ["a0", "a1", "a2", "a3"] {
        map.insert(k.into(), Dynamic::from_float(1.0));
    }
    let p = Dynamic::from_map(map);
    let y = record();
    let mut g = c.benchmark_group("rhai_call");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("fn id(y)", |b| {
        b.iter(|| {
            let mut scope = Scope::new();
            y.iter()
                .map(|v| engine.call_fn_with_options::<f64>(options(), &mut scope, &ast, "id", (*v,)).unwrap())
                .sum::<f64>()
        })
    });
    g.bench_function("fn id_p(y, p), p a 4-entry map", |b| {
        b.iter(|| {
            let mut scope = Scope::new();
            y.iter()
                .map(|v| {
                    engine.call_fn_with_options::<f64>(options(), &mut scope, &ast, "id_p", (*v, p.clone())).unwrap()
                })
                .sum::<f64>()
        })
    });
    g.finish();
}

fn fitting(c: &mut Criterion) {
    let y = record();
    let mut g = c.benchmark_group("fit");
    g.sample_size(10);
    g.throughput(Throughput::Elements(N as u64));
    for (name, model, theta) in models() {
        let r = model.q_vec(&y, &theta).unwrap();
        g.bench_with_input(BenchmarkId::from_parameter(name), &y, |b, y| b.iter(|| fit(&model, y, &r).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, call_overhead, evaluate, fitting);
criterion_main!(benches);
