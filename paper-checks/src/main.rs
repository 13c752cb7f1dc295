use paper_checks::fig2::*;
use gsph::*;
fn show(name: &str, r: Result<(DampingRun, Vec<Snapshot>), String>) {
    let (d, _) = r.unwrap();
    println!("{name:40} r(1.3)={:.3} r(2.7)={:.3} r(4)={:.3} zero={:.2} KE(1.3)={:.3e} KE(4)={:.3e} steps={} wall={:.1}",
        d.ratio_at(1.3), d.ratio_at(2.7), d.ratio_at(4.0), d.first_zero(), d.kinetic_at(1.3), d.kinetic_at(4.0), d.steps, d.wall_s);
}
fn main() {
    let which: String = std::env::args().nth(1).unwrap_or_default();
    let nx: usize = std::env::var("NX").ok().and_then(|s| s.parse().ok()).unwrap_or(40);
    use gsph::kernel::*; use gsph::riemann::*;
    for w in which.split(',') {
    match w {
        "sph-part" => show(w, run_scheme::<f64,_>(StandardSph::new(CubicSpline, 1.2), 1.2, nx, 4.0, &[], Equilibrium::Particle)),
        "cw03-part" => show(w, run_scheme::<f64,_>(Gsph::cw03(Gaussian, Exact::default(), 1.5), 1.5, nx, 4.0, &[], Equilibrium::Particle)),
        "cw03-m4" => show(w, run_scheme::<f64,_>(Gsph::cw03(CubicSpline, Exact::default(), 1.2), 1.2, nx, 4.0, &[], Equilibrium::Layer)),
        "sph-gauss" => show(w, run_scheme::<f64,_>(StandardSph::new(Gaussian, 1.5), 1.5, nx, 4.0, &[], Equilibrium::Layer)),
        "sph-novisc" => { let mut s = StandardSph::new(CubicSpline, 1.2); s.viscosity.alpha = 0.0; show(w, run_scheme::<f64,_>(s, 1.2, nx, 4.0, &[], Equilibrium::Layer)) },
        "gsph1-part" => show(w, run_scheme::<f64,_>(Gsph::i02(Gaussian, gsph::interpolant::Linear, Exact::default(), Order::First, 1.5), 1.5, nx, 4.0, &[], Equilibrium::Particle)),
        _ => {}
    }
    }
}
