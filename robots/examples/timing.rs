//! ns per call of a robot's `u_dot`, `inverse_dynamics` and `mass_matrix` at the first state of
//! its Pinocchio fixture, timed as `bench/peers/pinocchio_robot.cpp` times ABA, RNEA and CRBA
//! (iterations doubled past 50 ms, then the best of 5 rounds). `bench/peers/robots.sh` runs
//! both side by side, built with `-C target-cpu=native` and `-O3 -march=native`.
//!
//! usage: timing <panda|ur5|solo12|solo12_floating> <fixture.json>  -> "u_dot <ns> inverse_dynamics <ns> mass_matrix <ns>", then u'

use std::hint::black_box;
use std::time::Instant;

fn best_ns(mut f: impl FnMut()) -> f64 {
    let mut iters = 1u64;
    loop {
        let t = Instant::now();
        (0..iters).for_each(|_| f());
        if t.elapsed().as_secs_f64() > 0.05 {
            break;
        }
        iters *= 2;
    }
    (0..5)
        .map(|_| {
            let t = Instant::now();
            (0..iters).for_each(|_| f());
            t.elapsed().as_secs_f64() * 1e9 / iters as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn numbers<const N: usize>(state: &serde_json::Value, key: &str) -> [f64; N] {
    let v: Vec<f64> = state[key].as_array().expect(key).iter().map(|x| x.as_f64().expect("number")).collect();
    v.try_into().expect("length")
}

macro_rules! time_robot {
    ($m:ident, $state:expr) => {{
        use kane_robots::$m as m;
        let s = $state;
        let (q, u, a, tau) =
            (numbers::<{ m::NQ }>(s, "q"), numbers::<{ m::NU }>(s, "v"), numbers(s, "a"), numbers(s, "tau"));
        let p = [0.0; m::NP];
        let mut out = [0.0; m::NU];
        let mut efforts = [0.0; m::NW];
        let mut mass = [0.0; m::NU * m::NU];
        let fd = best_ns(|| m::u_dot(0.0, black_box(&q), black_box(&u), &p, black_box(&tau), &mut out).unwrap());
        let id = best_ns(|| {
            m::inverse_dynamics(0.0, black_box(&q), black_box(&u), black_box(&a), &p, &mut efforts).unwrap()
        });
        let mm = best_ns(|| m::mass_matrix(0.0, black_box(&q), &p, &mut mass).unwrap());
        m::u_dot(0.0, &q, &u, &p, &tau, &mut out).unwrap();
        println!("u_dot {fd:.1} inverse_dynamics {id:.1} mass_matrix {mm:.1}");
        println!("{}", out.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(" "));
    }};
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (robot, fixture) = match args.as_slice() {
        [_, r, f] => (r.as_str(), f),
        _ => {
            eprintln!("usage: timing <panda|ur5|solo12> <fixture.json>");
            std::process::exit(2);
        }
    };
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture).expect("fixture")).expect("JSON");
    let state = &json["states"][0];
    match robot {
        "panda" => time_robot!(panda, state),
        "ur5" => time_robot!(ur5, state),
        "solo12" => time_robot!(solo12, state),
        "solo12_floating" => time_robot!(solo12_floating, state),
        other => {
            eprintln!("unknown robot `{other}`");
            std::process::exit(2);
        }
    }
}
