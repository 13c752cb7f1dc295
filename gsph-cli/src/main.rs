//! `gsph run <scene> [options]`: see `gsph run --help`.

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::Parser;
use gsph_cli::cli::{Cli, Command};
use gsph_cli::run::{Status, run};

fn main() -> ExitCode {
    let cli = Cli::parse();
    let Command::Run(args) = cli.command;
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    // The first Ctrl-C asks the run to stop after its step and write a checkpoint; a second
    // one exits at once.
    let handler = move || {
        if flag.swap(true, Ordering::Relaxed) {
            std::process::exit(130);
        }
    };
    if let Err(e) = ctrlc::set_handler(handler) {
        eprintln!("gsph: cannot catch Ctrl-C ({e}); an interrupted run writes no checkpoint");
    }
    match run(
        args.params(),
        args.config.as_deref(),
        args.restart.as_deref(),
        &stop,
    ) {
        Ok(o) => {
            let quiet = args.quiet;
            let what = match o.status {
                Status::Finished => "finished",
                Status::StepLimit => "stopped at max_steps",
                Status::Interrupted => "interrupted",
            };
            if !quiet || o.status == Status::Interrupted {
                eprintln!(
                    "gsph: {what} at step {} t = {} ({} particles, {} steps in {:.2} s); output \
                     in {}",
                    o.step,
                    o.time,
                    o.particles,
                    o.steps_run,
                    o.seconds,
                    o.out.display()
                );
            }
            if o.status == Status::Interrupted {
                eprintln!("gsph: resume with `gsph run --restart {}`", o.out.display());
                return ExitCode::from(130);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("gsph: error: {e}");
            ExitCode::FAILURE
        }
    }
}
