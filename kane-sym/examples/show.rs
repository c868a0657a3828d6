fn main() {
    for name in kane_sym::models::NAMES {
        let s = kane_sym::models::by_name(name).unwrap().unwrap();
        let t = std::time::Instant::now();
        let eqs = kane_sym::kane::derive(&s).unwrap();
        let sol = eqs.solve(kane_sym::Inversion::Auto).unwrap();
        eprintln!("== {name} ({:?})", t.elapsed());
        eprintln!("q_dot = {:?}", eqs.q_dot.iter().map(|x| x.to_string()).collect::<Vec<_>>());
        eprintln!("A = {:?} B = {:?}", eqs.a.iter().map(|r| r.iter().map(|x| x.to_string()).collect::<Vec<_>>()).collect::<Vec<_>>(), eqs.b.iter().map(|x| x.to_string()).collect::<Vec<_>>());
        eprintln!("F = {:?}", eqs.f.iter().map(|x| x.to_string()).collect::<Vec<_>>());
        eprintln!("L = {:?}", eqs.l.iter().map(|x| x.to_string()).collect::<Vec<_>>());
        if let kane_sym::kane::Accelerations::Explicit(u) = &sol.u_dot {
            for x in u { eprintln!("  u' = {x}"); }
        }
        for x in &sol.constraint_forces { eprintln!("  Fc = {x}"); }
    }
}
