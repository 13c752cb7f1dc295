//! Runs the paper checks of Cha, Inutsuka & Nayakshin (2010) and prints one row per claim.
//!
//! ```text
//! cargo run --release -p paper-checks                 # every check, outputs in paper-checks/out/
//! cargo run --release -p paper-checks -- --check fig2 --nx 80 --out /tmp/fig2
//! cargo run --release -p paper-checks -- --json
//! ```

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use paper_checks::report::{self, Row};
use paper_checks::{fig1, fig2};

const HELP: &str = "\
paper-checks: numerical checks of Cha, Inutsuka & Nayakshin (2010), 'Kelvin-Helmholtz
instabilities with Godunov SPH', with gsph.

Usage: paper-checks [--check fig1|fig2] [--out <dir>] [--nx <n>] [--json] [--help]

  --check fig1|fig2  run one check (default: all)
                     fig1: force across a density step in pressure equilibrium (1-D, 2-D;
                           1:2 and 1:10; standard SPH, CW03, I02 GSPH linear/cubic)
                     fig2: perturbation damping test of section 3.2 to 4 t_sc
  --out <dir>        folder for the CSV and PNG files and checks.txt / checks.json
                     (default paper-checks/out)
  --nx <n>           Fig. 2 resolution: upper-layer columns (default 40, N = 2520;
                     80 gives N = 10080)
  --json             print the rows as a JSON array instead of a table
  --help             this text

Exit status: 0 if every asserted row passes, 1 if any fails, 2 on a usage or run error.";

struct Opts {
    checks: Vec<String>,
    out: PathBuf,
    nx: usize,
    json: bool,
}

fn parse() -> Result<Option<Opts>, String> {
    let mut o = Opts {
        checks: vec!["fig1".into(), "fig2".into()],
        out: PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/out")),
        nx: fig2::NX_DEFAULT,
        json: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--help" | "-h" => return Ok(None),
            "--json" => o.json = true,
            "--check" => {
                let c = value("--check")?;
                if c != "fig1" && c != "fig2" {
                    return Err(format!("unknown check '{c}' (expected fig1 or fig2)"));
                }
                o.checks = vec![c];
            }
            "--out" => o.out = PathBuf::from(value("--out")?),
            "--nx" => {
                let v = value("--nx")?;
                o.nx = v
                    .parse()
                    .ok()
                    .filter(|&n: &usize| n >= 8)
                    .ok_or(format!("--nx needs an integer >= 8, got '{v}'"))?;
            }
            other => return Err(format!("unknown argument '{other}' (see --help)")),
        }
    }
    Ok(Some(o))
}

fn main() -> ExitCode {
    let opts = match parse() {
        Ok(Some(o)) => o,
        Ok(None) => {
            println!("{HELP}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let mut rows: Vec<Row> = Vec::new();
    for c in &opts.checks {
        let t = Instant::now();
        let result = match c.as_str() {
            "fig1" => fig1::check(&fig1::Config::default(), Some(&opts.out)),
            _ => fig2::check(opts.nx, Some(&opts.out)),
        };
        match result {
            Ok(r) => {
                eprintln!(
                    "{c}: {} rows in {:.1} s, outputs in {}",
                    r.len(),
                    t.elapsed().as_secs_f64(),
                    opts.out.display()
                );
                rows.extend(r);
            }
            Err(e) => {
                eprintln!("error: {c}: {e}");
                return ExitCode::from(2);
            }
        }
    }
    let (table, json) = (report::table(&rows), report::json(&rows));
    for (name, text) in [("checks.txt", &table), ("checks.json", &json)] {
        let path = opts.out.join(name);
        if let Err(e) = std::fs::write(&path, text) {
            eprintln!("warning: {}: {e}", path.display());
        }
    }
    if opts.json {
        println!("{json}");
    } else {
        print!("{table}");
    }
    let asserted = rows.iter().filter(|r| r.asserted()).count();
    let failed = rows.iter().filter(|r| !r.pass).count();
    eprintln!("{asserted} asserted rows, {failed} failed");
    if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
