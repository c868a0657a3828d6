//! Time to derive and emit each zoo model (Kane's method, solve, lower, emit).
//! `cargo bench -p kane-examples --bench derive`

use criterion::{Criterion, criterion_group, criterion_main};
use kane_sym::generate::{Options, derive_and_emit};

fn derive(c: &mut Criterion) {
    let mut g = c.benchmark_group("derive_and_emit");
    g.sample_size(10);
    for name in ["paper_ex1", "paper_ex2", "paper_ex3", "four_bar", "chaplygin_sleigh", "rolling_disc", "pendulum_cart_1", "pendulum_cart_2", "pendulum_cart_5", "pendulum_cart_10", "pendulum_cart_20", "whipple_bicycle"] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let s = kane_sym::models::by_name(name).expect("zoo").expect("builds");
                std::hint::black_box(derive_and_emit(&s, &Options::default()).expect("derives"))
            })
        });
    }
    g.finish();

    // The same models under a scene: every parameter fixed, the input absent, no constraint
    // forces (what a controller with known hardware links).
    let mut g = c.benchmark_group("derive_and_emit_scene");
    g.sample_size(10);
    for n in [5usize, 10] {
        let mut scene = kane_sym::Scene::new().fix("g", 981, 100).without_input("F");
        for i in 0..=n {
            scene = scene.fix(&format!("m{i}"), 1, 1);
        }
        for i in 1..=n {
            scene = scene.fix(&format!("l{i}"), 1, 1);
        }
        let options = Options { scene, constraint_forces: false, ..Options::default() };
        let name = format!("pendulum_cart_{n}");
        let s = kane_sym::models::by_name(&name).expect("zoo").expect("builds");
        let full = derive_and_emit(&s, &Options::default()).expect("derives");
        let lean = derive_and_emit(&s, &options).expect("derives");
        let ops = |g: &kane_sym::generate::Generated| g.counts.iter().filter(|(f, _)| f.starts_with("u_dot")).map(|(_, c)| c.total()).sum::<usize>();
        eprintln!("{name}: u_dot ops {} without a scene, {} with", ops(&full), ops(&lean));
        g.bench_function(&name, |b| b.iter(|| std::hint::black_box(derive_and_emit(&s, &options).expect("derives"))));
    }
    // The benchmark bicycle with its published parameters fixed (the head angle stays a
    // parameter: pi/10 is not rational), no rear-wheel torque, no constraint forces.
    let mut scene = kane_sym::Scene::new().without_input("T_thetaR");
    for (n, num, den) in kane_sym::models::BENCHMARK_PARAMETERS {
        scene = scene.fix(n, *num, *den);
    }
    let options = Options { scene, constraint_forces: false, ..Options::default() };
    let s = kane_sym::models::whipple_bicycle().expect("builds");
    let full = derive_and_emit(&s, &Options::default()).expect("derives");
    let lean = derive_and_emit(&s, &options).expect("derives");
    let ops = |g: &kane_sym::generate::Generated| g.counts.iter().filter(|(f, _)| f.starts_with("u_dot")).map(|(_, c)| c.total()).sum::<usize>();
    eprintln!("whipple_bicycle: u_dot ops {} without a scene, {} with", ops(&full), ops(&lean));
    g.bench_function("whipple_bicycle", |b| b.iter(|| std::hint::black_box(derive_and_emit(&s, &options).expect("derives"))));
    g.finish();
}

criterion_group!(benches, derive);
criterion_main!(benches);
