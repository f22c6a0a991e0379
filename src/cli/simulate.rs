//! `tipoff simulate`: one launch, its summary, and optionally its time history.

use crate::evaluate::Setup;
use crate::input::{ParamSource, parse_assignment};
use crate::model::{Conventions, Drive, Guideway, Options, Params};
use crate::response::{METRICS, Measured, Report, Summary};
use crate::study::store::history::{HISTORY_SUMMARY, check_dir, check_file, job_id, write_history};
use anyhow::Context;
use std::path::PathBuf;

/// `--set`'s help: every name the parameter table has.
fn set_help() -> String {
    format!(
        "Override one parameter (repeatable), e.g. --set L=10 or --set theta_E=30deg; names \
         (`tipoff params` lists units and ranges): {}",
        crate::model::param_list()
    )
}

#[derive(Debug, clap::Args)]
pub struct Args {
    /// JSON object of parameter values, e.g. {"L": 10, "d": 3.2}.
    #[arg(long, value_name = "FILE.json")]
    pub(super) spec: Option<PathBuf>,
    #[arg(long = "set", value_name = "NAME=VALUE", help = set_help())]
    pub(super) set: Vec<String>,
    /// Rigid guideway (Y ≡ 0), the Yao & Zhang comparison model.
    #[arg(long)]
    pub(super) rigid: bool,
    /// Which reading of the paper to follow: `consistent` (physics an independent finite-element
    /// model agrees with) or `paper` (the paper's equations as printed).
    #[arg(long, default_value = "consistent", value_name = "consistent|paper")]
    pub(super) conventions: Conventions,
    /// Constant speed V (m/s) from t = 0 instead of the thrust curve.
    #[arg(long, value_name = "V", conflicts_with = "motor")]
    pub(super) speed: Option<f64>,
    /// A motor's thrust curve instead of the paper's ramp: a RASP .eng file (FILE#NAME picks one
    /// of several motors in it) or a CSV table with columns t (s) and thrust (N).
    #[arg(long, value_name = "FILE[#NAME]")]
    pub(super) motor: Option<String>,
    /// A measured rail profile: CSV with columns x and r (m, r positive towards the rail),
    /// added to any irregularity the parameters give; it must cover every x a shoe visits.
    #[arg(long, value_name = "FILE.csv")]
    pub(super) rail_profile: Option<PathBuf>,
    /// Print exactly one JSON object with the summary on stdout.
    #[arg(long)]
    pub(super) json: bool,
    /// Write the time history as CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub(super) out: Option<PathBuf>,
    /// Draw the time histories (this run and the other guideway overlaid) into DIR, with their
    /// CSV files and summaries.
    #[arg(long, value_name = "DIR")]
    pub(super) plot: Option<PathBuf>,
    /// Write every K-th row of time histories (the first, last and t_F rows always).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub(super) stride: usize,
    /// Write --out or --plot even over another run's history, or into a sweep's results
    /// directory (by default they are kept and the command refuses).
    #[arg(long)]
    pub(super) force: bool,
}

pub fn run(args: Args) -> anyhow::Result<i32> {
    let mut params = Params::default();
    // Which parameters were given, for the ones a motor replaces.
    let mut given: Vec<(String, String)> = Vec::new();
    if let Some(path) = &args.spec {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        crate::input::apply_json(&mut params, &text, &ParamSource::File(path.clone()))?;
        if let Ok(serde_json::Value::Object(map)) = serde_json::from_str(&text) {
            let at = path.display();
            given.extend(map.keys().map(|k| (k.clone(), format!("{at}: $.{k}"))));
        }
    }
    for item in &args.set {
        let (name, value) = parse_assignment(item)?;
        params
            .set(&name, value)
            .with_context(|| format!("--set {item}"))?;
        given.push((name, format!("--set {item}")));
    }
    // A value out of its range is refused naming where it was given (the file and its JSON
    // path, or the --set), as a sweep's spec is.
    if let Err(e) = params.validate() {
        let at = match &e {
            crate::model::ParamError::OutOfRange { name, .. } => given
                .iter()
                .rev()
                .find(|(n, _)| n == name)
                .map(|(_, at)| at),
            _ => None,
        };
        match at {
            Some(at) => anyhow::bail!("{at}: {e}"),
            None => return Err(e.into()),
        }
    }
    let drive = match (&args.motor, args.speed) {
        (Some(motor), _) => {
            if let Some((name, at)) = given
                .iter()
                .find(|(n, _)| crate::motor::RAMP_ONLY.contains(&n.as_str()))
            {
                let why = crate::motor::ramp_only_refusal(name, &format!("--motor {motor}"));
                anyhow::bail!("{at}: {why}");
            }
            Drive::Motor(std::sync::Arc::new(crate::motor::load(motor)?))
        }
        (None, Some(v)) => Drive::Speed(v),
        (None, None) => Drive::Thrust,
    };
    let rail_profile = match &args.rail_profile {
        Some(path) => Some(std::sync::Arc::new(crate::profile::load(path)?)),
        None => None,
    };
    let setup = Setup {
        conventions: args.conventions,
        drive,
        rail_profile,
        ..Setup::default()
    };
    let options = setup.options(if args.rigid {
        Guideway::Rigid
    } else {
        Guideway::Elastic
    });
    anyhow::ensure!(args.stride >= 1, "--stride must be at least 1");
    // Refused before anything runs: nothing is written over what is not this run's.
    if let Some(path) = &args.out {
        check_file(path, args.force)?;
    }
    let run_record = serde_json::json!({
        "params": params,
        "conventions": options.conventions,
        "drive": match &options.drive {
            Drive::Thrust => serde_json::json!("thrust"),
            Drive::Motor(c) => serde_json::json!({ "motor": c }),
            Drive::Speed(v) => serde_json::json!({ "speed": v }),
        },
        "rail_profile": options.rail_profile,
        "stride": args.stride,
    });
    if let Some(dir) = &args.plot {
        check_dir(dir, &job_id(&run_record), args.force)?;
    }
    let (summary, history) = if args.out.is_some() {
        let (s, h) = crate::simulate_with_history(&params, options.clone())?;
        (s, Some(h))
    } else {
        (crate::simulate(&params, options.clone())?, None)
    };
    if let (Some(path), Some(history)) = (&args.out, &history) {
        write_history(path, history, args.stride)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if let Some(dir) = &args.plot {
        plot_histories(dir, &params, options.clone(), args.stride, &run_record)?;
        super::report::refresh(dir, false);
    }
    let report = Report::new(summary, &params, &options);
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        print_summary(&params, &options, &summary);
        if let Some(r) = &report.motor {
            print_motor(r);
        }
        for n in &report.notes {
            println!("  note: {n}");
        }
    }
    Ok(0)
}

fn print_motor(r: &crate::model::MotorReport) {
    println!("  motor {}", r.name);
    println!("  {:<26} {:>14.1} N s", "Total impulse", r.total_impulse);
    println!("  {:<26} {:>14.6} s", "Burn time", r.burn_time);
    println!(
        "  {:<26} {:>14.1} N",
        "Thrust at tip-off", r.thrust_at_tipoff
    );
    if let Some(m) = r.propellant_burnt_at_tipoff {
        println!("  {:<26} {:>14.4} kg", "Propellant burnt by t_R", m);
    }
    if let Some(c) = r.exhaust_velocity {
        println!("  {:<26} {:>14.2} m/s", "Exhaust velocity", c);
    }
    println!("  note: {}", r.note);
}

/// Runs the launch on both guideways and writes their histories, summaries and chart to `dir`.
fn plot_histories(
    dir: &std::path::Path,
    params: &Params,
    options: Options,
    stride: usize,
    run: &serde_json::Value,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut runs = Vec::new();
    for guideway in [Guideway::Elastic, Guideway::Rigid] {
        let (summary, history) = crate::simulate_with_history(
            params,
            Options {
                guideway,
                ..options.clone()
            },
        )?;
        let name = match guideway {
            Guideway::Elastic => "elastic",
            Guideway::Rigid => "rigid",
        };
        write_history(&dir.join(format!("history-{name}.csv")), &history, stride)?;
        runs.push((name, summary, history));
    }
    let summaries: serde_json::Map<String, serde_json::Value> = runs
        .iter()
        .map(|(n, s, _)| {
            (
                n.to_string(),
                serde_json::to_value(s).expect("a summary serializes"),
            )
        })
        .collect();
    let json = serde_json::json!({
        "params": params,
        "conventions": options.conventions,
        "summary": summaries,
        "run": job_id(run),
    });
    std::fs::write(
        dir.join(HISTORY_SUMMARY),
        serde_json::to_string_pretty(&json)? + "\n",
    )?;
    let fig = crate::chart::HistoryFigure {
        title: format!(
            "Time histories, {} convention (t_F = {:.4} s, t_R = {:.4} s)",
            options.conventions, runs[0].1.t_front_off, runs[0].1.t_rear_off
        ),
        t_front_off: runs[0].1.t_front_off,
        t_rear_off: runs[0].1.t_rear_off,
        elastic: runs[0].2.samples.clone(),
        rigid: runs[1].2.samples.clone(),
        yaw: [runs[0].2.yaw.clone(), runs[1].2.yaw.clone()],
    };
    // The running surface along the path, when the rail is not straight.
    let launch = crate::model::Launch::new(params, options.clone())?;
    if !launch.surface.is_flat() {
        let (x0, x1) = (params.zeta_r, params.l);
        let points = (0..=800)
            .map(|i| {
                let x = x0 + (x1 - x0) * i as f64 / 800.0;
                (x, Some(1e3 * launch.rail(x).0))
            })
            .collect();
        let rail = crate::chart::LineFigure {
            title: "Running surface r(x) along the shoes' path".into(),
            subtitle: format!(
                "r positive towards the rail; rear shoe from x = {x0} m, both leave at x = {} m",
                params.l
            ),
            x: "x".into(),
            x_title: "x along the guideway (m)".into(),
            x_labels: Vec::new(),
            y: "r (mm)".into(),
            series: vec![crate::chart::Series {
                label: "r(x)".into(),
                points,
                notes: Vec::new(),
            }],
            mark: crate::chart::Mark::None,
            x_log: false,
        };
        for f in crate::chart::save(&rail, &dir.join("rail"))? {
            eprintln!("chart: {}", f.display());
        }
    }
    for f in crate::chart::save(&fig, &dir.join("time-history"))? {
        eprintln!("chart: {}", f.display());
    }
    Ok(())
}

fn print_summary(p: &Params, o: &Options, s: &Summary) {
    let guideway = match o.guideway {
        Guideway::Elastic => format!("elastic, N = {}", p.n),
        Guideway::Rigid => "rigid".to_string(),
    };
    println!(
        "tipoff: {guideway} guideway, {} convention, dt = {} s",
        o.conventions, p.dt
    );
    let measured = Measured {
        summary: *s,
        rigid: None,
    };
    for m in METRICS {
        let Some(value) = (m.get)(&measured) else {
            continue;
        };
        let unit = if m.unit == "1" { "" } else { m.unit };
        let value = if m.unit == "1" && value.fract() == 0.0 {
            format!("{value:>14}")
        } else {
            format!("{value:>14.6}")
        };
        println!("  {:<26} {value} {unit:<6} {}", m.title, m.name);
    }
    if crate::response::pulled_off(|n| measured.value(n)) == Some(true) {
        println!(
            "  warning: {} = 1: a shoe's normal force takes the sign opposite to its static one \
             (on top of the rail, the shoe would have to pull on the rail; slung under it, push)",
            crate::response::PULL_OFF
        );
    }
}
