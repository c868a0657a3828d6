//! Example 2's dynamics in `f32`, for targets without an FPU for doubles. `#![no_std]`, no
//! allocation: the generated functions take and fill fixed-size arrays.
#![no_std]

/// Example 2 in `f32`.
pub mod paper_ex2 {
    include!(concat!(env!("OUT_DIR"), "/paper_ex2.rs"));
}

#[cfg(test)]
mod tests {
    use kane_runtime::Model;

    /// f32 code agrees with the f64 model to f32 accuracy: each output is ~20 operations on
    /// O(1) values, so a few hundred f32 ulps (2^-23 ~ 1.2e-7) bound it; 1e-5 relative.
    #[test]
    fn f32_matches_f64() {
        let (q, u, p, w) = ([0.1f64, -0.2, 0.7], [0.3, -0.5, 0.41], [1.7], [0.2, -0.4, 0.9, 0.2, 0.35]);
        let mut ref64 = [0.0; 3];
        kane_runtime::models::paper_ex2::Model.u_dot(0.0, &q, &u, &p, &w, &mut ref64).unwrap();
        let f = |a: &[f64]| a.iter().map(|x| *x as f32).collect::<std::vec::Vec<f32>>();
        extern crate std;
        let (q32, u32_, p32, w32) = (f(&q), f(&u), f(&p), f(&w));
        let mut out = [0.0f32; 3];
        super::paper_ex2::u_dot(0.0, &q32.try_into().unwrap(), &u32_.try_into().unwrap(), &p32.try_into().unwrap(), &w32.try_into().unwrap(), &mut out)
            .unwrap();
        for i in 0..3 {
            let rel = ((out[i] as f64) - ref64[i]).abs() / ref64[i].abs().max(1e-3);
            assert!(rel < 1e-5, "u{}': f32 {} vs f64 {} (rel {rel:e})", i + 1, out[i], ref64[i]);
        }
    }
}
