use tipoff::model::{Guideway, Options, Params};
fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(2000);
    let modes: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10);
    let rigid = args.next().is_some();
    let p = Params {
        n: modes,
        ..Params::default()
    };
    let o = Options {
        guideway: if rigid {
            Guideway::Rigid
        } else {
            Guideway::Elastic
        },
        ..Options::default()
    };
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        acc += tipoff::simulate(&p, o).unwrap().max_pitch_rate;
    }
    println!(
        "{:.3} ms per run ({acc})",
        t.elapsed().as_secs_f64() * 1e3 / n as f64
    );
}
