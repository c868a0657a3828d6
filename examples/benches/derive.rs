//! Time to derive and emit each zoo model (Kane's method, solve, lower, emit).
//! `cargo bench -p kane-examples --bench derive`

use criterion::{Criterion, criterion_group, criterion_main};
use kane_sym::generate::{Options, derive_and_emit};

fn derive(c: &mut Criterion) {
    let mut g = c.benchmark_group("derive_and_emit");
    g.sample_size(10);
    for name in ["paper_ex1", "paper_ex2", "paper_ex3", "four_bar", "chaplygin_sleigh", "rolling_disc", "pendulum_cart_1", "pendulum_cart_2", "pendulum_cart_5", "pendulum_cart_10", "pendulum_cart_20"] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let s = kane_sym::models::by_name(name).expect("zoo").expect("builds");
                std::hint::black_box(derive_and_emit(&s, &Options::default()).expect("derives"))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, derive);
criterion_main!(benches);
