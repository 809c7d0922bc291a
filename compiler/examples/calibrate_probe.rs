#[path = "../tests/common/mod.rs"]
mod common;
use nalgebra::DMatrix;
fn main() {
    let bil = wing_compiler::build_bilinear(&common::model(&common::Spec::triangular(1.0))).unwrap();
    let n = bil.n_theta();
    let j = DMatrix::from_row_slice(n, n, &bil.dense(&bil.parts.j0));
    let k = DMatrix::from_row_slice(n, n, &bil.dense(&bil.parts.k));
    let l = j.cholesky().unwrap().l();
    let li = l.clone().try_inverse().unwrap();
    let a = &li * k * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut e: Vec<f64> = a.symmetric_eigen().eigenvalues.iter().copied().collect();
    e.sort_by(|x, y| x.partial_cmp(y).unwrap());
    println!("first eigenvalues (k=1): {:?}", &e[..8]);
    let w1 = e[3].sqrt();
    let kc = (4.0 / w1).powi(2);
    println!("w1(k=1) = {w1}, k = {kc:.6e}");
    for x in &e[3..10] {
        println!("w = {}", (x * kc).sqrt());
    }
}
