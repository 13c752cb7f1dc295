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

use paper_checks::checks::{self, CHECKS, Check, Settings};
use paper_checks::report::{self, Row};
use paper_checks::{Error, Result, fig2, fig3, fig5, fig7};

/// The help text, with one entry per check of [`CHECKS`].
fn help() -> String {
    let names: Vec<&str> = CHECKS.iter().map(|c| c.name).collect();
    let mut checks = String::new();
    for c in &CHECKS {
        for (k, line) in c.about.lines().enumerate() {
            let head = if k == 0 {
                format!("{}: ", c.name)
            } else {
                String::new()
            };
            checks.push_str(&format!("                     {head:<6}{}\n", line.trim()));
        }
    }
    format!(
        "\
paper-checks: numerical checks of Cha, Inutsuka & Nayakshin (2010), 'Kelvin-Helmholtz
instabilities with Godunov SPH', with gsph.

Usage: paper-checks [--check <name>] [--out <dir>] [--nx <n>] [--columns <n>]
                    [--glass-n <n>] [--quick | --full] [--study] [--json]

  --check <name>     run one check (default: all): {names}
{checks}  --out <dir>        folder for the CSV and PNG files and checks.txt / checks.json
                     (default paper-checks/out)
  --nx <n>           Fig. 2 resolution: upper-layer columns (default {nx}, N = 2520;
                     80 gives N = 10080)
  --columns <n>      KHI resolution (fig3-fig6): upper-layer columns (default {columns},
                     N = {khi_n}; the paper's N = 1e5 is about 240)
  --glass-n <n>      blob resolution (fig7): particles of the glass tile (default {glass_n},
                     N = {blob_n}; the paper's N = 1e5 is about 3910)
  --quick            the figures (fig1-fig7) only: fig2 at nx = {quick_nx}, the KHI at
                     {quick_c} columns (fig5 at {quick_c5}), the blob at a glass of {quick_g}
                     (claims that need resolution fail); with --check also the KHI ablation
                     at {quick_c} columns, the shear ablation at nx = 32
  --full             the paper's N = 1e5: the KHI at {full_c} columns, the blob at a
                     glass of {full_g}; fig2-contrast at 1:100 too, the KHI ablation at
                     32/48/64 columns, the shear ablation at nx = 32 and 64 (hours)
  --study            instead of the checks, the resolution studies of fig3 and fig7 (or of
                     the one --check names): I02 GSPH on the KHI 1:2 scene at {study}
                     columns to 1 tau_KH; the blob test (I02 GSPH, standard SPH) at
                     glasses of {study_glass}
  --json             print the rows as a JSON array instead of a table
  --help             this text

Exit status: 0 if every asserted row passes, 1 if any fails, 2 on a usage or run error.",
        names = names.join(", "),
        nx = fig2::NX_DEFAULT,
        columns = fig3::COLUMNS,
        study = fig3::STUDY_COLUMNS.map(|c| c.to_string()).join(", "),
        study_glass = fig7::STUDY_GLASS_N.map(|c| c.to_string()).join(", "),
        glass_n = fig7::GLASS_N,
        quick_c = fig3::QUICK_COLUMNS,
        quick_c5 = fig5::QUICK_COLUMNS,
        quick_nx = fig2::NX_QUICK,
        quick_g = fig7::QUICK_GLASS_N,
        full_c = fig3::FULL_COLUMNS,
        full_g = fig7::FULL_GLASS_N,
        blob_n = blob_particles(fig7::GLASS_N),
        khi_n = gsph::scene::khi::Khi::cin10_1to2()
            .layout(fig3::COLUMNS)
            .len(),
    )
}

/// Particles of the blob scene with a glass of `n`: the box holds 24 tiles, of which the blob
/// covers π r_b²/(16/χ) (ambient particles inside it dropped, blob particles added).
fn blob_particles(n: usize) -> usize {
    let b = gsph::scene::blob::Blob::cin10();
    let tile_area = b.tile * b.tile;
    let box_area = (b.hi[0] - b.lo[0]) * (b.hi[1] - b.lo[1]);
    let blob_area = std::f64::consts::PI * b.radius * b.radius;
    (n as f64 * ((box_area - blob_area) + blob_area * b.chi) / tile_area).round() as usize
}

/// A resolution study: writes its files into the folder, returns its rows.
type Study = fn(Option<&std::path::Path>) -> Result<Vec<Row>>;

struct Opts {
    checks: Vec<&'static Check>,
    out: PathBuf,
    settings: Settings,
    json: bool,
    study: bool,
}

fn parse() -> Result<Option<Opts>> {
    let mut o = Opts {
        checks: CHECKS.iter().collect(),
        out: PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/out")),
        settings: Settings::default(),
        json: false,
        study: false,
    };
    let mut named = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| {
            args.next()
                .ok_or_else(|| Error::Usage(format!("{name} needs a value")))
        };
        match a.as_str() {
            "--help" | "-h" => return Ok(None),
            "--json" => o.json = true,
            "--study" => o.study = true,
            "--quick" => o.settings = Settings::quick(),
            "--full" => o.settings = Settings::full(),
            "--check" => {
                let c = value("--check")?;
                let names: Vec<&str> = CHECKS.iter().map(|c| c.name).collect();
                let check = checks::find(&c).ok_or_else(|| {
                    Error::Usage(format!(
                        "unknown check '{c}' (expected {})",
                        names.join(" or ")
                    ))
                })?;
                o.checks = vec![check];
                named = true;
            }
            "--out" => o.out = PathBuf::from(value("--out")?),
            "--columns" => {
                let v = value("--columns")?;
                o.settings.khi_columns =
                    v.parse().ok().filter(|&n: &usize| n >= 16).ok_or_else(|| {
                        Error::Usage(format!("--columns needs an integer >= 16, got '{v}'"))
                    })?;
            }
            "--glass-n" => {
                let v = value("--glass-n")?;
                o.settings.glass_n =
                    v.parse().ok().filter(|&n: &usize| n >= 64).ok_or_else(|| {
                        Error::Usage(format!("--glass-n needs an integer >= 64, got '{v}'"))
                    })?;
            }
            "--nx" => {
                let v = value("--nx")?;
                o.settings.nx = v.parse().ok().filter(|&n: &usize| n >= 8).ok_or_else(|| {
                    Error::Usage(format!("--nx needs an integer >= 8, got '{v}'"))
                })?;
            }
            other => {
                return Err(Error::Usage(format!(
                    "unknown argument '{other}' (see --help)"
                )));
            }
        }
    }
    if o.settings.quick && !named {
        o.checks.retain(|c| c.figure);
    }
    Ok(Some(o))
}

fn main() -> ExitCode {
    let opts = match parse() {
        Ok(Some(o)) => o,
        Ok(None) => {
            println!("{}", help());
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let start = Instant::now();
    let mut rows: Vec<Row> = Vec::new();
    if opts.study {
        let studies: [(&str, Study); 2] = [("fig3", fig3::study), ("fig7", fig7::study)];
        for (name, study) in studies {
            if !opts.checks.iter().any(|c| c.name == name) {
                continue;
            }
            match study(Some(&opts.out)) {
                Ok(r) => rows.extend(r),
                Err(e) => {
                    eprintln!("error: {name} study: {e}");
                    return ExitCode::from(2);
                }
            }
        }
    }
    let checks: &[&Check] = if opts.study { &[] } else { &opts.checks };
    for c in checks {
        let t = Instant::now();
        match (c.run)(&opts.settings, Some(&opts.out)) {
            Ok(r) => {
                eprintln!(
                    "{}: {} rows in {:.1} s, outputs in {}",
                    c.name,
                    r.len(),
                    t.elapsed().as_secs_f64(),
                    opts.out.display()
                );
                rows.extend(r);
            }
            Err(e) => {
                eprintln!("error: {}: {e}", c.name);
                return ExitCode::from(2);
            }
        }
    }
    let (table, json) = (report::table(&rows), report::json(&rows));
    for (name, text) in [("checks.txt", &table), ("checks.json", &json)] {
        let path = opts.out.join(name);
        if let Err(e) = std::fs::write(&path, text) {
            eprintln!("warning: {}", Error::io(&path, e));
        }
    }
    if opts.json {
        println!("{json}");
    } else {
        print!("{table}");
    }
    let asserted = rows.iter().filter(|r| r.asserted()).count();
    let failed = rows.iter().filter(|r| !r.pass).count();
    eprintln!(
        "{asserted} asserted rows, {failed} failed; {:.1} s in all",
        start.elapsed().as_secs_f64()
    );
    if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
