//! Quick probe of derivation time versus model size (the real benchmark is benches/).
#[path = "../tests/common/mod.rs"]
mod common;
fn main() {
    for refine in [1.0, 2.0, 4.0, 8.0, 11.0] {
        let mut s = common::Spec::triangular(0.05);
        s.spacing = 0.01 / refine;
        let m = common::model(&s);
        let t = std::time::Instant::now();
        let sym = wing_compiler::compile(&m).unwrap();
        let t1 = t.elapsed();
        let bil = sym.evaluate(&sym.default_params()).unwrap();
        let t2 = t.elapsed();
        println!(
            "n={} derive {:?} total {:?} entries {} arena {}",
            bil.n_masses(),
            t1,
            t2,
            bil.stored_entries(),
            sym.arena.len()
        );
    }
}
