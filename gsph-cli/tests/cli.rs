//! The run layer: parameters, snapshots read back, restart bit for bit, refused checkpoints,
//! failure evidence. Tiny scenes (a 100-particle Sod tube, a few steps).

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use clap::Parser;
use gsph::interpolant::Linear;
use gsph::kernel::{CubicSpline, Gaussian};
use gsph::riemann::Exact;
use gsph::scene::ShockTube;
use gsph::{ForceScheme, Gsph, Order, Particles, Real, RunConfig, StandardSph};
use gsph_cli::Error;
use gsph_cli::checkpoint::{self, CheckpointError};
use gsph_cli::cli::{Cli, Command};
use gsph_cli::params::{Params, Precision, SceneName};
use gsph_cli::run::{CHECKPOINT, DIAGNOSTICS, FAILURE, SERIES, Status, run};
use gsph_cli::snapshot;
use vtkio::model::{Attribute, DataSet, IOBuffer, Piece, Vtk};

/// A fresh, empty folder under the target directory.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn sod(out: &Path, scheme: &str) -> Params {
    Params {
        scene: Some(SceneName::Sod),
        scheme: Some(scheme.into()),
        n: Some(100),
        t_end: Some(0.2),
        snapshot_every: Some(0.002),
        sort_every: Some(4),
        checkpoint_every_seconds: Some(0.0),
        out: Some(out.to_path_buf()),
        quiet: Some(true),
        ..Params::default()
    }
}

fn go(p: Params, restart: Option<&Path>) -> Result<gsph_cli::run::Outcome, Error> {
    run(p, None, restart, &AtomicBool::new(false))
}

/// The gsph2 Sod run of [`sod`] in `out` to the step limit `steps` (resumed from `out` if
/// `resume`).
fn gsph2_sod_to_step(out: &Path, steps: u64, resume: bool) -> gsph_cli::run::Outcome {
    let p = Params {
        max_steps: Some(steps),
        ..sod(out, "gsph2")
    };
    go(p, resume.then_some(out)).unwrap()
}

fn read_checkpoint<T: Real, const D: usize>(
    path: &Path,
    scheme: &str,
) -> checkpoint::Checkpoint<T, D> {
    checkpoint::decode(&std::fs::read(path).unwrap(), scheme).unwrap()
}

fn bits<T: Real>(v: &[T]) -> Vec<u64> {
    v.iter().map(|x| x.to_f64().to_bits()).collect()
}

/// 2K steps straight (two threads) against `split` steps, checkpoint, restart (one thread), the
/// rest: the final states agree in every bit, and so do the diagnostics, the snapshots and the
/// series. The runs reorder every 4 steps: a split at 8 resumes with a reorder (the I02 step
/// needs the saved cell order), a split at 9 between reorders (the KDK step kicks with the saved
/// derivatives).
fn restart_is_bit_identical<const D: usize>(scheme: &str, n: usize, split: u64, name: &str) {
    let dim = D;
    const K: u64 = 8;
    let straight = scratch(&format!("{name}-straight"));
    let dir = scratch(&format!("{name}-split"));
    let with = |out: &Path, steps: u64, threads: usize| Params {
        dim: Some(dim),
        n: Some(n),
        max_steps: Some(steps),
        threads: Some(threads),
        ..sod(out, scheme)
    };
    let a = go(with(&straight, 2 * K, 2), None).unwrap();
    assert_eq!((a.status, a.step), (Status::StepLimit, 2 * K));
    let b = go(with(&dir, split, 2), None).unwrap();
    assert_eq!((b.status, b.step), (Status::StepLimit, split));
    let resumed = Params {
        max_steps: Some(2 * K),
        threads: Some(1),
        ..Params::default()
    };
    let c = go(resumed, Some(&dir)).unwrap();
    assert_eq!(
        (c.status, c.step, c.steps_run),
        (Status::StepLimit, 2 * K, 2 * K - split)
    );
    assert_eq!(a.time.to_bits(), c.time.to_bits());

    let canonical = scheme
        .parse::<gsph::select::SchemeSpec>()
        .unwrap()
        .in_dim(dim)
        .to_string();
    let x = read_checkpoint::<f64, D>(&straight.join(CHECKPOINT), &canonical);
    let y = read_checkpoint::<f64, D>(&dir.join(CHECKPOINT), &canonical);
    let (s, t) = (&x.state, &y.state);
    assert_eq!(s.time.to_bits(), t.time.to_bits());
    assert_eq!((s.step, s.evaluated), (t.step, t.evaluated));
    assert_eq!(s.cell_order, t.cell_order);
    let (p, q) = (&s.particles, &t.particles);
    let vbits = |v: &[gsph::nalgebra::SVector<f64, D>]| {
        v.iter()
            .flat_map(|x| x.iter().map(|c| c.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(vbits(&p.x), vbits(&q.x), "x");
    assert_eq!(vbits(&p.v), vbits(&q.v), "v");
    for (name, a, b) in [
        ("m", &p.m, &q.m),
        ("u", &p.u, &q.u),
        ("h", &p.h, &q.h),
        ("rho", &p.rho, &q.rho),
        ("P", &p.p, &q.p),
        ("c", &p.c, &q.c),
        ("du", &s.derivatives.du, &t.derivatives.du),
    ] {
        assert_eq!(bits(a), bits(b), "{name}");
    }
    assert_eq!(p.tag, q.tag);
    assert_eq!(vbits(&s.derivatives.a), vbits(&t.derivatives.a), "a");
    assert_eq!(x.record.snapshots, y.record.snapshots);
    assert!(
        x.record.snapshots.len() > 2,
        "snapshots were written during the steps"
    );

    let file = |dir: &Path, f: &str| std::fs::read(dir.join(f)).unwrap();
    assert_eq!(file(&straight, DIAGNOSTICS), file(&dir, DIAGNOSTICS));
    assert_eq!(file(&straight, SERIES), file(&dir, SERIES));
    for k in 0..x.record.snapshots.len() {
        for ext in ["vtu", "csv"] {
            let f = format!("{}.{ext}", snapshot::stem(k));
            assert_eq!(file(&straight, &f), file(&dir, &f), "{f}");
        }
    }
}

#[test]
fn restart_of_gsph2_is_bit_identical() {
    restart_is_bit_identical::<1>("gsph2/exact/linear/vanleer", 100, 8, "restart-gsph2-8");
    restart_is_bit_identical::<1>("gsph2/exact/linear/vanleer", 100, 9, "restart-gsph2-9");
}

#[test]
fn restart_of_standard_sph_is_bit_identical() {
    restart_is_bit_identical::<1>("sph", 100, 8, "restart-sph-8");
    restart_is_bit_identical::<1>("sph", 100, 9, "restart-sph-9");
}

#[test]
fn restart_of_a_2d_tube_is_bit_identical() {
    restart_is_bit_identical::<2>("cw03/hllc", 300, 8, "restart-2d-8");
    restart_is_bit_identical::<2>("sph/balsara=on", 300, 9, "restart-2d-9");
}

/// Every point field of a `.vtu` read back with vtkio's reader.
fn point_fields(path: &Path) -> (IOBuffer, Vec<(String, IOBuffer)>) {
    let vtk = Vtk::import(path).unwrap();
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an unstructured grid");
    };
    assert_eq!(pieces.len(), 1);
    let Piece::Inline(piece) = pieces.into_iter().next().unwrap() else {
        panic!("piece not inline");
    };
    let fields = piece
        .data
        .point
        .into_iter()
        .map(|a| match a {
            Attribute::DataArray(d) => (d.name, d.data),
            Attribute::Field { name, .. } => panic!("field attribute {name}"),
        })
        .collect();
    (piece.points, fields)
}

fn as_f64(b: IOBuffer) -> Vec<u64> {
    match b {
        IOBuffer::F64(v) => v.into_iter().map(f64::to_bits).collect(),
        IOBuffer::F32(v) => v.into_iter().map(|x| (x as f64).to_bits()).collect(),
        other => panic!("not a float buffer: {other:?}"),
    }
}

fn padded<T: Real, const D: usize>(v: &[gsph::nalgebra::SVector<T, D>]) -> Vec<u64> {
    v.iter()
        .flat_map(|x| (0..3).map(move |a| if a < D { x[a].to_f64() } else { 0.0 }.to_bits()))
        .collect()
}

fn round_trip<T: Real, const D: usize, S: ForceScheme<T, D>>(scheme: S, n: usize, name: &str) {
    let scene = ShockTube::sod()
        .scene::<T, D>(n, ForceScheme::<T, D>::eta(&scheme))
        .unwrap();
    let mut sim = scene.into_simulation(scheme, RunConfig::default()).unwrap();
    for _ in 0..3 {
        sim.advance(1.0).unwrap();
    }
    let mut p: Particles<T, D> = sim.particles().clone();
    p.tag = (0..p.len() as u32).map(|i| i * 7 % 5).collect();
    let dir = scratch(name);
    let vtu = dir.join("s.vtu");
    snapshot::write_vtu(&vtu, &p, "round trip").unwrap();
    let (points, fields) = point_fields(&vtu);
    assert_eq!(as_f64(points), padded(&p.x));
    let names: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["rho", "P", "u", "v", "h", "m", "tag"]);
    for (name, data) in fields {
        let native = matches!(
            (&data, T::NAME),
            (IOBuffer::F32(_), "f32") | (IOBuffer::F64(_), "f64") | (IOBuffer::U32(_), _)
        );
        assert!(native, "{name} stored as {data:?}");
        match name.as_str() {
            "rho" => assert_eq!(as_f64(data), bits(&p.rho)),
            "P" => assert_eq!(as_f64(data), bits(&p.p)),
            "u" => assert_eq!(as_f64(data), bits(&p.u)),
            "v" => assert_eq!(as_f64(data), padded(&p.v)),
            "h" => assert_eq!(as_f64(data), bits(&p.h)),
            "m" => assert_eq!(as_f64(data), bits(&p.m)),
            "tag" => assert_eq!(data, IOBuffer::U32(p.tag.clone())),
            other => panic!("unexpected field {other}"),
        }
    }

    // The CSV gives back the same values.
    let csv = dir.join("s.csv");
    snapshot::write_csv(&csv, &p).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), snapshot::csv_header(D));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), p.len());
    for (i, row) in rows.iter().enumerate() {
        let mut want: Vec<f64> = (0..D).map(|a| p.x[i][a].to_f64()).collect();
        want.extend((0..D).map(|a| p.v[i][a].to_f64()));
        want.extend([p.rho[i], p.p[i], p.u[i], p.h[i], p.m[i]].map(|x| x.to_f64()));
        want.push(p.tag[i] as f64);
        // Written in T's shortest form: parse as T to compare exactly.
        let got: Vec<u64> = row
            .iter()
            .map(|&x| {
                if T::NAME == "f32" {
                    (x as f32) as f64
                } else {
                    x
                }
                .to_bits()
            })
            .collect();
        assert_eq!(
            got,
            want.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            "row {i}"
        );
    }
}

#[test]
fn snapshot_round_trips_f64_1d() {
    let scheme = Gsph::i02(Gaussian, Linear, Exact::default(), Order::Second, 1.5);
    round_trip::<f64, 1, _>(scheme, 200, "round-trip-f64-1d");
}

#[test]
fn snapshot_round_trips_f32_2d() {
    round_trip::<f32, 2, _>(StandardSph::new(CubicSpline, 1.2), 300, "round-trip-f32-2d");
}

/// The entries (time, file) of `series.pvd` in `dir`, after checking its Collection frame, and
/// with every listed file read back as VTK.
fn pvd_entries(dir: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(dir.join(SERIES)).unwrap();
    assert!(text.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\""));
    assert!(text.trim_end().ends_with("</Collection>\n</VTKFile>"));
    let entries: Vec<(f64, String)> = text
        .lines()
        .filter(|l| l.trim_start().starts_with("<DataSet"))
        .map(|l| {
            let attr = |k: &str| {
                let start = l.find(&format!("{k}=\"")).unwrap() + k.len() + 2;
                let end = start + l[start..].find('"').unwrap();
                l[start..end].to_string()
            };
            (attr("timestep").parse().unwrap(), attr("file"))
        })
        .collect();
    for (k, (_, file)) in entries.iter().enumerate() {
        assert_eq!(*file, format!("{}.vtu", snapshot::stem(k)));
        assert!(Vtk::import(dir.join(file)).is_ok(), "{file}");
    }
    entries
}

#[test]
fn pvd_lists_every_snapshot_with_its_time() {
    let dir = scratch("pvd");
    let p = Params {
        t_end: Some(0.01),
        snapshot_every: Some(0.004),
        ..sod(&dir, "gsph2")
    };
    let o = go(p, None).unwrap();
    assert_eq!(o.status, Status::Finished);
    let entries = pvd_entries(&dir);
    // t = 0, 0.004, 0.008 and the end time 0.01.
    assert_eq!(entries.len(), 4);
    for (k, want) in [0.0, 0.004, 0.008, 0.01].iter().enumerate() {
        assert!((entries[k].0 - want).abs() < 1e-12, "{entries:?}");
    }
    assert!((o.time - 0.01).abs() < 1e-12);
}

/// A 2-D shear-layer run gives the same kind of series: a snapshot every 0.03 to t = 0.09, each
/// with every particle and the point fields of the format.
#[test]
fn shear_run_writes_a_time_series() {
    let dir = scratch("pvd-shear");
    let p = Params {
        scene: Some(SceneName::Shear),
        nx: Some(16),
        t_end: Some(0.09),
        snapshot_every: Some(0.03),
        quiet: Some(true),
        out: Some(dir.clone()),
        ..Params::default()
    };
    let o = go(p, None).unwrap();
    assert_eq!(o.status, Status::Finished);
    let entries = pvd_entries(&dir);
    assert_eq!(entries.len(), 4);
    for (k, (t, file)) in entries.iter().enumerate() {
        assert!((t - 0.03 * k as f64).abs() < 1e-12, "{entries:?}");
        let (points, fields) = point_fields(&dir.join(file));
        assert_eq!(as_f64(points).len(), 3 * 256);
        let names: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
        for want in ["rho", "P", "u", "v", "h", "m", "tag"] {
            assert!(names.contains(&want), "{file}: {names:?}");
        }
    }
}

#[test]
fn corrupt_truncated_and_foreign_checkpoints_are_refused() {
    let dir = scratch("refused");
    gsph2_sod_to_step(&dir, 3, false);
    let path = dir.join(CHECKPOINT);
    let good = std::fs::read(&path).unwrap();
    let scheme = "gsph2/exact/linear/minmod";
    assert!(checkpoint::decode::<f64, 1>(&good, scheme).is_ok());
    let refused = |bytes: &[u8]| checkpoint::decode::<f64, 1>(bytes, scheme).unwrap_err();

    let mut flipped = good.clone();
    flipped[good.len() / 2] ^= 0x10;
    assert!(matches!(
        refused(&flipped),
        CheckpointError::Checksum { .. }
    ));
    let mut last = good.clone();
    *last.last_mut().unwrap() ^= 1;
    assert!(matches!(refused(&last), CheckpointError::Checksum { .. }));
    let cut = &good[..good.len() - 100];
    assert_eq!(
        refused(cut),
        CheckpointError::Truncated {
            expected: good.len() as u64,
            found: cut.len() as u64
        }
    );
    assert!(matches!(
        refused(&good[..10]),
        CheckpointError::Truncated { .. }
    ));
    let mut longer = good.clone();
    longer.push(0);
    assert!(matches!(
        refused(&longer),
        CheckpointError::TrailingBytes { .. }
    ));
    let mut version = good.clone();
    version[8] = 2;
    assert_eq!(
        refused(&version),
        CheckpointError::Version {
            found: 2,
            supported: checkpoint::FORMAT_VERSION
        }
    );
    assert_eq!(
        refused(b"PK\x03\x04 not a checkpoint at all"),
        CheckpointError::NotACheckpoint
    );
    assert!(matches!(
        checkpoint::decode::<f64, 1>(&good, "sph").unwrap_err(),
        CheckpointError::Incompatible { what: "scheme", .. }
    ));
    assert!(matches!(
        checkpoint::decode::<f32, 1>(&good, scheme).unwrap_err(),
        CheckpointError::Incompatible {
            what: "precision",
            ..
        }
    ));
    assert!(matches!(
        checkpoint::decode::<f64, 2>(&good, scheme).unwrap_err(),
        CheckpointError::Incompatible {
            what: "dimension",
            ..
        }
    ));

    // Through the run command: the corrupt file is refused, and so is a restart that names
    // another scheme or precision.
    std::fs::write(&path, &flipped).unwrap();
    let e = go(Params::default(), Some(&dir)).unwrap_err();
    assert!(
        matches!(
            &e,
            Error::Checkpoint {
                source: CheckpointError::Checksum { .. },
                ..
            }
        ),
        "{e}"
    );
    std::fs::write(&path, &good).unwrap();
    let other = Params {
        scheme: Some("sph".into()),
        ..Params::default()
    };
    let e = go(other, Some(&dir)).unwrap_err();
    assert!(
        matches!(e, Error::RestartMismatch { key: "scheme", .. }),
        "{e}"
    );
    let other = Params {
        precision: Some(Precision::F32),
        ..Params::default()
    };
    let e = go(other, Some(&dir)).unwrap_err();
    assert!(
        matches!(
            e,
            Error::RestartMismatch {
                key: "precision",
                ..
            }
        ),
        "{e}"
    );
    // The same scheme in another spelling is the same run.
    let same = Params {
        scheme: Some("gsph2".into()),
        max_steps: Some(4),
        ..Params::default()
    };
    assert_eq!(go(same, Some(&dir)).unwrap().step, 4);
}

#[test]
fn a_failed_step_keeps_the_last_good_state() {
    let dir = scratch("failure");
    // Every step is shorter than dt_min: the first step collapses.
    let p = Params {
        dt_min: Some(0.5),
        dt_max: Some(1.0),
        ..sod(&dir, "gsph2")
    };
    let e = go(p, None).unwrap_err();
    let Error::Step {
        error,
        step,
        time,
        snapshot,
        checkpoint,
    } = &e
    else {
        panic!("{e}");
    };
    assert!(
        matches!(error, gsph::Error::TimeStepCollapse { dt_min: 0.5, .. }),
        "{error}"
    );
    assert_eq!((*step, *time), (0, 0.0));
    assert_eq!(snapshot, &dir.join("failure.vtu"));
    assert_eq!(checkpoint, &dir.join(FAILURE));
    let msg = e.to_string();
    assert!(
        msg.contains("particle") && msg.contains("failure.vtu") && msg.contains("failure.bin"),
        "{msg}"
    );
    // The evidence is the initial state.
    let ck = read_checkpoint::<f64, 1>(checkpoint, "gsph2/exact/linear/minmod");
    let start = ShockTube::sod().scene::<f64, 1>(100, 1.5).unwrap();
    assert_eq!(bits(&ck.state.particles.u), bits(&start.particles.u));
    let (_, fields) = point_fields(snapshot);
    assert_eq!(fields.len(), 7);
}

#[test]
fn a_raised_stop_flag_writes_a_checkpoint_that_resumes() {
    let dir = scratch("stop");
    let o = run(sod(&dir, "sph"), None, None, &AtomicBool::new(true)).unwrap();
    assert_eq!((o.status, o.step), (Status::Interrupted, 0));
    let ck = read_checkpoint::<f64, 1>(&dir.join(CHECKPOINT), "sph");
    assert_eq!(ck.state.step, 0);
    let resumed = Params {
        max_steps: Some(2),
        ..Params::default()
    };
    assert_eq!(go(resumed, Some(&dir)).unwrap().step, 2);
}

#[test]
fn parameter_file_command_line_and_params_toml() {
    let dir = scratch("params");
    let file = dir.join("run.toml");
    std::fs::write(
        &file,
        format!(
            "scene = \"sod\"\nscheme = \"sph\"\nn = 60\nt_end = 0.002\nquiet = true\nout = {:?}\n",
            dir.join("out")
        ),
    )
    .unwrap();
    // The command line overrides the file.
    let cli = Params {
        scheme: Some("cw03".into()),
        ..Params::default()
    };
    let o = run(cli, Some(&file), None, &AtomicBool::new(false)).unwrap();
    assert_eq!(o.status, Status::Finished);
    let written = std::fs::read_to_string(dir.join("out/params.toml")).unwrap();
    let again = Params::from_toml(&written).unwrap();
    assert_eq!(again.scheme.as_deref(), Some("cw03/exact"));
    assert_eq!(again.n, Some(60));
    assert_eq!(again.t_end, Some(0.002));
    // params.toml is complete: resolving it gives itself back.
    let resolved = again.resolve().unwrap();
    assert_eq!(resolved.to_params(), again);
    assert_eq!(resolved.to_toml().unwrap(), written);

    // Unknown keys and wrong types name the key.
    let e = Params::from_toml("scene = \"sod\"\nt_ned = 1.0\n").unwrap_err();
    assert!(e.contains("t_ned"), "{e}");
    let e = Params::from_toml("n = \"many\"\n").unwrap_err();
    assert!(e.contains("n"), "{e}");
    std::fs::write(&file, "scene = \"sod\"\nsnapshot_evry = 0.1\n").unwrap();
    let e = run(
        Params::default(),
        Some(&file),
        None,
        &AtomicBool::new(false),
    )
    .unwrap_err();
    assert!(
        matches!(&e, Error::Config { message, .. } if message.contains("snapshot_evry")),
        "{e}"
    );
}

#[test]
fn out_of_range_values_name_the_key() {
    let base = |f: fn(&mut Params)| {
        let mut p = Params {
            scene: Some(SceneName::Sod),
            ..Params::default()
        };
        f(&mut p);
        p.resolve().unwrap_err().key
    };
    assert_eq!(base(|p| p.t_end = Some(-1.0)), "t_end");
    assert_eq!(base(|p| p.t_end = Some(f64::NAN)), "t_end");
    assert_eq!(base(|p| p.snapshot_every = Some(0.0)), "snapshot_every");
    assert_eq!(base(|p| p.dim = Some(4)), "dim");
    assert_eq!(base(|p| p.n = Some(5)), "n");
    assert_eq!(base(|p| p.nx = Some(64)), "nx");
    assert_eq!(base(|p| p.left = Some([1.0, 0.0, 1.0])), "left");
    assert_eq!(base(|p| p.scheme = Some("sph/hllc".into())), "scheme");
    assert_eq!(base(|p| p.force_factor = Some(0.0)), "force_factor");
    assert_eq!(base(|p| p.dt_min = Some(-1.0)), "dt_min");
    assert_eq!(base(|p| p.dt_max = Some(1e-20)), "dt_max");
    assert_eq!(base(|p| p.diagnostics_every = Some(0)), "diagnostics_every");
    assert_eq!(base(|p| p.max_steps = Some(0)), "max_steps");
    assert_eq!(
        base(|p| p.checkpoint_every_seconds = Some(-1.0)),
        "checkpoint_every_seconds"
    );
    assert_eq!(base(|p| p.scene = None), "scene");
    let shear = |f: fn(&mut Params)| {
        let mut p = Params {
            scene: Some(SceneName::Shear),
            ..Params::default()
        };
        f(&mut p);
        p.resolve().map(|_| ()).map_err(|e| e.key)
    };
    assert_eq!(shear(|_| ()), Ok(()));
    assert_eq!(shear(|p| p.dim = Some(3)), Err("dim"));
    assert_eq!(shear(|p| p.n = Some(100)), Err("n"));
    assert_eq!(
        shear(|p| p.ends = Some(gsph_cli::params::Ends::Open)),
        Err("ends")
    );
    let tube = |f: fn(&mut Params)| {
        let mut p = Params {
            scene: Some(SceneName::Tube),
            left: Some([1.0, 0.0, 1.0]),
            right: Some([0.5, 0.0, 0.5]),
            ..Params::default()
        };
        f(&mut p);
        p.resolve().map(|_| ()).map_err(|e| e.key)
    };
    assert_eq!(tube(|_| ()), Ok(()));
    assert_eq!(tube(|p| p.right = None), Err("right"));
    assert_eq!(tube(|p| p.gamma = Some(1.0)), Err("gamma"));
    assert_eq!(tube(|p| p.left = Some([-1.0, 0.0, 1.0])), Err("left"));
}

#[test]
fn command_line_parses_into_params() {
    let cli = Cli::try_parse_from([
        "gsph",
        "run",
        "tube",
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--dim",
        "2",
        "--scheme",
        "gsph2/hllc",
        "--precision",
        "f32",
        "--t-end",
        "0.1",
        "--quiet",
        "--snapshot-every",
        "0.05",
        "--threads",
        "1",
        "--ends",
        "open",
    ])
    .unwrap();
    let Command::Run(args) = cli.command;
    let p = args.params();
    assert_eq!(p.scene, Some(SceneName::Tube));
    assert_eq!(p.left, Some([1.0, 0.0, 1.0]));
    assert_eq!(p.right, Some([0.125, 0.0, 0.1]));
    assert_eq!(p.precision, Some(Precision::F32));
    assert_eq!((p.dim, p.t_end, p.quiet), (Some(2), Some(0.1), Some(true)));
    let r = p.resolve().unwrap();
    assert_eq!(r.scheme.to_string(), "gsph2/hllc/linear/minmod");
    assert!(Cli::try_parse_from(["gsph", "run", "sod", "--left", "1,2"]).is_err());
    // A negative value parses and is then refused by name.
    let cli = Cli::try_parse_from(["gsph", "run", "sod", "--t-end", "-1"]).unwrap();
    let Command::Run(args) = cli.command;
    assert_eq!(args.params().resolve().unwrap_err().key, "t_end");
    assert!(Cli::try_parse_from(["gsph", "run", "nowhere"]).is_err());
    for scene in [
        "sod",
        "toro1",
        "toro2",
        "toro3",
        "toro4",
        "toro5",
        "shear",
        "khi-1to2",
        "khi-1to10",
        "khi-diagonal",
        "step-1to2",
        "step-1to10",
        "damping",
        "blob",
    ] {
        let cli = Cli::try_parse_from(["gsph", "run", scene]).unwrap();
        let Command::Run(args) = cli.command;
        assert!(args.params().resolve().is_ok(), "{scene}");
    }
}

/// Every scene runs a few steps with its defaults at a small resolution, in f32.
#[test]
fn every_scene_runs() {
    for (scene, res) in [
        (SceneName::Toro1, 60),
        (SceneName::Toro2, 60),
        (SceneName::Toro3, 60),
        (SceneName::Toro4, 60),
        (SceneName::Toro5, 60),
        (SceneName::Shear, 16),
        (SceneName::Khi1to2, 16),
        (SceneName::Khi1to10, 16),
        (SceneName::KhiDiagonal, 16),
        (SceneName::Blob, 64),
    ] {
        let dir = scratch(&format!("scene-{scene}"));
        let by_count = scene.is_tube() || scene == SceneName::Blob;
        let p = Params {
            scene: Some(scene),
            precision: Some(Precision::F32),
            n: by_count.then_some(res),
            nx: (!by_count).then_some(res),
            max_steps: Some(2),
            quiet: Some(true),
            out: Some(dir.clone()),
            ..Params::default()
        };
        let o = go(p, None).unwrap_or_else(|e| panic!("{scene}: {e}"));
        assert_eq!(o.step, 2, "{scene}");
        let diag = std::fs::read_to_string(dir.join(DIAGNOSTICS)).unwrap();
        let rows: Vec<&str> = diag.lines().collect();
        assert_eq!(rows.len(), 4, "{scene}: header and rows for steps 0, 1, 2");
        let last: Vec<f64> = rows[3].split(',').map(|x| x.parse().unwrap()).collect();
        let metric = *last.last().unwrap();
        assert!(
            metric.is_finite() && metric >= 0.0,
            "{scene}: metric {metric}"
        );
        let mass_drift = last[last.len() - 4];
        assert!(mass_drift.abs() < 1e-6, "{scene}: mass drift {mass_drift}");
    }
}

/// An arbitrary tube (`tube` with `--left`, `--right`, `--gamma`) runs in 3-D: the total mass is
/// conserved to round-off and the momentum across the tube (z) stays at round-off, since the
/// states and the lattice are uniform across it.
#[test]
fn arbitrary_tube_runs_in_3d() {
    let dir = scratch("tube-3d");
    let p = Params {
        scene: Some(SceneName::Tube),
        dim: Some(3),
        n: Some(6000),
        left: Some([1.0, 0.0, 1.0]),
        right: Some([0.25, 0.0, 0.1795]),
        gamma: Some(1.4),
        scheme: Some("sph".into()),
        max_steps: Some(3),
        quiet: Some(true),
        out: Some(dir.clone()),
        ..Params::default()
    };
    let o = go(p, None).unwrap();
    assert_eq!(o.step, 3);
    let cols = csv_columns(&dir.join(DIAGNOSTICS));
    assert_eq!(cols["step"], [0.0, 1.0, 2.0, 3.0]);
    assert!(
        cols["mass_drift"].iter().all(|d| d.abs() < 1e-14),
        "{:?}",
        cols["mass_drift"]
    );
    // No force along the walls of the tube's cross-section.
    assert!(
        cols["p_z"].iter().all(|p| p.abs() < 1e-12),
        "{:?}",
        cols["p_z"]
    );
    assert!(cols["l1_rho"].iter().all(|e| e.is_finite()));
}

/// A write killed before its rename leaves a partial `checkpoint.bin.tmp` and the previous
/// checkpoint intact: the restart reads the intact one and continues bit for bit like a run that
/// was never interrupted.
#[test]
fn a_killed_checkpoint_write_leaves_the_previous_checkpoint() {
    let straight = scratch("atomic-straight");
    gsph2_sod_to_step(&straight, 6, false);
    let dir = scratch("atomic-split");
    gsph2_sod_to_step(&dir, 3, false);
    let ckpt = dir.join(CHECKPOINT);
    let good = std::fs::read(&ckpt).unwrap();
    // What a kill between write and rename leaves: the new bytes, cut short, beside the old file.
    let mut tmp = ckpt.as_os_str().to_owned();
    tmp.push(".tmp");
    std::fs::write(&tmp, &good[..good.len() / 2]).unwrap();
    assert_eq!(std::fs::read(&ckpt).unwrap(), good);
    gsph2_sod_to_step(&dir, 6, true);
    let canonical = "gsph2/exact/linear/minmod";
    let a = read_checkpoint::<f64, 1>(&straight.join(CHECKPOINT), canonical).state;
    let b = read_checkpoint::<f64, 1>(&ckpt, canonical).state;
    assert_eq!((a.step, b.step), (6, 6));
    assert_eq!(bits(&a.particles.u), bits(&b.particles.u));
    assert_eq!(
        a.particles
            .x
            .iter()
            .map(|x| x[0].to_bits())
            .collect::<Vec<_>>(),
        b.particles
            .x
            .iter()
            .map(|x| x[0].to_bits())
            .collect::<Vec<_>>()
    );
    // The completed write replaced the partial temporary file.
    assert!(!std::path::Path::new(&tmp).exists());
}

/// The columns of a CSV file by header name.
fn csv_columns(path: &Path) -> std::collections::HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: std::collections::HashMap<String, Vec<f64>> =
        names.iter().map(|n| (n.clone(), Vec::new())).collect();
    for line in lines {
        for (name, v) in names.iter().zip(line.split(',')) {
            cols.get_mut(name).unwrap().push(v.parse().unwrap());
        }
    }
    cols
}

/// A few steps of a Fig. 1 or Fig. 2 scene with `scheme`: the initial snapshot has the scene's
/// stated state, and the run conserves mass exactly and momentum along the periodic axes to
/// round-off. Returns the folder.
fn fig_scene<const D: usize>(
    scene: SceneName,
    scheme: &str,
    nx: usize,
    chi: Option<usize>,
    layer_rho: impl Fn(&std::collections::HashMap<String, Vec<f64>>, usize) -> f64,
    interior: impl Fn(&std::collections::HashMap<String, Vec<f64>>, usize) -> bool,
    periodic_axes: &[usize],
) -> PathBuf {
    let name = format!(
        "fig-{scene}-{D}d-{}-chi{}",
        scheme.replace('/', "_"),
        chi.unwrap_or(0)
    );
    let dir = scratch(&name);
    let p = Params {
        scene: Some(scene),
        scheme: Some(scheme.into()),
        dim: Some(D),
        nx: Some(nx),
        chi,
        max_steps: Some(4),
        sort_every: Some(2),
        quiet: Some(true),
        out: Some(dir.clone()),
        ..Params::default()
    };
    let o = go(p, None).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!((o.status, o.step), (Status::StepLimit, 4), "{name}");

    // The initial state: at rest, u = P₀/((γ − 1) ρ_layer) exactly, and the summation density
    // and pressure of the interior particles those of their layer.
    let (gamma, p0) = match scene {
        SceneName::Damping => (
            gsph::scene::Damping::GAMMA,
            gsph::scene::Damping::pressure(),
        ),
        _ => (5.0 / 3.0, 1.0),
    };
    let snap = csv_columns(&dir.join(format!("{}.csv", snapshot::stem(0))));
    let n = snap["rho"].len();
    assert_eq!(n, o.particles);
    let mut checked = 0;
    for i in 0..n {
        let rho = layer_rho(&snap, i);
        assert_eq!(snap["u"][i], p0 / ((gamma - 1.0) * rho), "{name}: u of {i}");
        for a in ["vx", "vy"].iter().take(D) {
            assert_eq!(snap[*a][i], 0.0, "{name}: {a} of {i}");
        }
        if interior(&snap, i) {
            checked += 1;
            assert!(
                (snap["rho"][i] / rho - 1.0).abs() < 1e-2,
                "{name}: rho of {i} = {} in a layer of {rho}",
                snap["rho"][i]
            );
            assert!(
                (snap["P"][i] / p0 - 1.0).abs() < 2e-2,
                "{name}: P of {i} = {}",
                snap["P"][i]
            );
        }
    }
    assert!(checked > n / 4, "{name}: {checked} interior particles");

    // Mass exactly, momentum along the periodic axes to round-off of Σ m |v|.
    let diag = csv_columns(&dir.join(DIAGNOSTICS));
    assert_eq!(diag["mass"].len(), 5);
    assert!(diag["mass_drift"].iter().all(|&d| d == 0.0), "{name}");
    let canonical = scheme
        .parse::<gsph::select::SchemeSpec>()
        .unwrap()
        .in_dim(D)
        .to_string();
    let end = read_checkpoint::<f64, D>(&dir.join(CHECKPOINT), &canonical).state;
    let q = &end.particles;
    let scale: f64 = (0..q.len()).map(|i| q.m[i] * q.v[i].norm()).sum();
    assert!(scale > 0.0, "{name}: the particles stay at rest");
    for &axis in periodic_axes {
        let p: f64 = (0..q.len()).map(|i| q.m[i] * q.v[i][axis]).sum();
        assert!(
            p.abs() <= 1e-12 * scale,
            "{name}: momentum {p} along {axis}, scale {scale}"
        );
    }
    dir
}

/// The density steps of Fig. 1 (1:2 in 1-D and 2-D, 1:10 in 1-D) and the damping test of
/// Fig. 2 run from `gsph run` with the scenes' stated states; I02 GSPH conserves the total
/// energy of the periodic steps to round-off, and standard SPH pushes the particles at rest
/// apart (the spurious repulsion, `max_speed` > 0).
#[test]
fn fig1_and_fig2_scenes_run_with_their_stated_states() {
    use gsph::scene::{Damping, DensityStep};
    let step = |ratio: f64, nx: usize| {
        let lat = DensityStep::cin10(ratio, nx).lattice::<1>().unwrap();
        let (x_a, len, dx_l) = (lat.x_a, lat.hi[0], lat.dx_l);
        let layer = move |s: &std::collections::HashMap<String, Vec<f64>>, i: usize| {
            if s["x"][i] < x_a { ratio } else { 1.0 }
        };
        // More than 8 light spacings from both interfaces (x = 0 ≡ len and x = x_a).
        let interior = move |s: &std::collections::HashMap<String, Vec<f64>>, i: usize| {
            let x = s["x"][i];
            let d = x.min((x - x_a).abs()).min(len - x);
            d > 8.0 * dx_l
        };
        (layer, interior)
    };
    for (scheme, ratio, nx) in [("gsph2", 2.0, 17), ("sph", 2.0, 17), ("gsph2", 10.0, 17)] {
        let (layer, interior) = step(ratio, nx);
        let scene = if ratio == 2.0 {
            SceneName::Step1to2
        } else {
            SceneName::Step1to10
        };
        let dir = fig_scene::<1>(scene, scheme, nx, None, layer, interior, &[0]);
        let diag = csv_columns(&dir.join(DIAGNOSTICS));
        if scheme == "gsph2" {
            for &e in &diag["energy_drift"] {
                assert!(e.abs() < 1e-12, "{scene} {scheme}: energy drift {e}");
            }
        } else {
            assert!(diag["max_speed"][4] > 0.0 && diag["max_speed"][0] == 0.0);
        }
    }
    let (layer, interior) = step(2.0, 17);
    fig_scene::<2>(
        SceneName::Step1to2,
        "gsph2",
        17,
        None,
        layer,
        interior,
        &[0, 1],
    );

    // The damping test at the paper's 1:2 (`--chi` unset) and at 1:10.
    for chi in [None, Some(10)] {
        let damping = Damping::cin10().with_chi(chi.unwrap_or(2));
        let lay = damping.layout(16);
        let upper = lay.a * lay.b;
        fig_scene::<2>(
            SceneName::Damping,
            "gsph2",
            16,
            chi,
            move |s, i| {
                if (s["tag"][i] as usize) < upper {
                    Damping::RHO_UPPER
                } else {
                    damping.rho_lower()
                }
            },
            // Beyond the density support (3 h) of the other layer; the mirror walls continue
            // the lattices.
            |s, i| s["y"][i].abs() > 0.95,
            &[0],
        );
    }
}

/// The new scenes' dimensions and resolutions are checked by key.
#[test]
fn fig_scene_parameters_name_the_key() {
    let resolve = |args: &[&str]| {
        let mut all = vec!["gsph", "run"];
        all.extend_from_slice(args);
        let Command::Run(a) = Cli::try_parse_from(all).unwrap().command;
        a.params().resolve().map_err(|e| e.key)
    };
    let r = resolve(&["step-1to2"]).unwrap();
    assert_eq!(
        (r.dim, r.resolution),
        (1, gsph_cli::params::Resolution::Columns(41))
    );
    let crossing = gsph::scene::DensityStep::cin10(2.0, 41).crossing_time();
    assert_eq!(r.t_end, crossing);
    assert_eq!(resolve(&["step-1to10", "--dim", "2"]).map(|r| r.dim), Ok(2));
    assert_eq!(resolve(&["step-1to2", "--dim", "3"]).err(), Some("dim"));
    assert_eq!(resolve(&["step-1to2", "--n", "100"]).err(), Some("n"));
    let d = resolve(&["damping"]).unwrap();
    assert_eq!(
        (d.dim, d.resolution),
        (2, gsph_cli::params::Resolution::Columns(40))
    );
    assert_eq!(d.t_end, 4.0 * gsph::scene::Damping::T_SC);
    assert_eq!(resolve(&["damping", "--dim", "1"]).err(), Some("dim"));
    assert_eq!(resolve(&["damping", "--ends", "open"]).err(), Some("ends"));
    assert_eq!(d.chi, Some(2));
    assert_eq!(
        resolve(&["damping", "--chi", "10"]).map(|r| r.chi),
        Ok(Some(10))
    );
    assert_eq!(resolve(&["damping", "--chi", "0"]).err(), Some("chi"));
    assert_eq!(resolve(&["khi-1to2", "--chi", "10"]).err(), Some("chi"));
    assert_eq!(resolve(&["step-1to2"]).map(|r| r.chi), Ok(None));
    let file = Params::from_toml("scene = \"step-1to10\"\nnx = 20\n").unwrap();
    assert_eq!(file.scene, Some(SceneName::Step1to10));
    assert_eq!(file.nx, Some(20));
}

/// The blob of Fig. 7 from `gsph run`: the initial snapshot has the scene's stated state (wind
/// at Mach 5 in the ambient, the blob at rest, u of the ambient and χ times less in the blob,
/// pressure equilibrium to the glass's density scatter), the diagnostics carry the cloud
/// fraction, and its parameters are checked by key.
#[test]
fn blob_scene_runs_with_its_stated_state() {
    use gsph::scene::blob::Blob;
    let dir = scratch("blob");
    let p = Params {
        scene: Some(SceneName::Blob),
        scheme: Some("gsph2".into()),
        n: Some(256),
        max_steps: Some(2),
        quiet: Some(true),
        out: Some(dir.clone()),
        ..Params::default()
    };
    let o = go(p, None).unwrap();
    assert_eq!((o.status, o.step), (Status::StepLimit, 2));
    let blob = Blob::cin10();
    let snap = csv_columns(&dir.join(format!("{}.csv", snapshot::stem(0))));
    let (p0, u_a) = (blob.pressure(), blob.u_ambient());
    // Beyond the density support 3 h of the other fluid: h = 1.5 √(m/ρ), m = 16/256.
    let support = |rho: f64| 3.0 * 1.5 * (16.0 / 256.0 / rho).sqrt();
    let (r_in, r_out) = (blob.radius - support(blob.chi), blob.radius + support(1.0));
    let (mut interior, mut worst) = (0, 0.0f64);
    for (i, &tag) in snap["tag"].iter().enumerate() {
        let inside = tag == 1.0;
        let (vx, u) = if inside {
            (0.0, u_a / blob.chi)
        } else {
            (blob.v_ambient(), u_a)
        };
        assert_eq!((snap["vx"][i], snap["vy"][i]), (vx, 0.0), "v of {i}");
        assert!((snap["u"][i] / u - 1.0).abs() < 1e-6, "u of {i}");
        let r = snap["x"][i].hypot(snap["y"][i]);
        if r < r_in || r > r_out {
            interior += 1;
            worst = worst.max((snap["P"][i] / p0 - 1.0).abs());
        }
    }
    // Three times the glass's rms density scatter (1 %) bounds it (measured 1.4 %).
    assert!(
        worst < 0.03,
        "pressure off by {worst} of P0 away from the edge"
    );
    assert!(interior > snap["rho"].len() / 2);
    let diag = csv_columns(&dir.join(DIAGNOSTICS));
    let f0 = diag["cloud_fraction"][0];
    assert!(f0 > 0.5 && f0 < 1.3, "initial cloud fraction {f0}");

    // A resume takes the box and the gas without the glass: two more steps from the checkpoint
    // end where four steps straight do.
    let resumed = Params {
        max_steps: Some(4),
        ..Params::default()
    };
    let c = go(resumed, Some(&dir)).unwrap();
    assert_eq!((c.status, c.step, c.steps_run), (Status::StepLimit, 4, 2));
    let straight = scratch("blob-straight");
    let p = Params {
        scene: Some(SceneName::Blob),
        scheme: Some("gsph2".into()),
        n: Some(256),
        max_steps: Some(4),
        quiet: Some(true),
        out: Some(straight.clone()),
        ..Params::default()
    };
    go(p, None).unwrap();
    let name = "gsph2"
        .parse::<gsph::select::SchemeSpec>()
        .unwrap()
        .in_dim(2)
        .to_string();
    let x = read_checkpoint::<f64, 2>(&straight.join(CHECKPOINT), &name);
    let y = read_checkpoint::<f64, 2>(&dir.join(CHECKPOINT), &name);
    let pos = |s: &checkpoint::Checkpoint<f64, 2>| {
        s.state
            .particles
            .x
            .iter()
            .flat_map(|x| [x[0].to_bits(), x[1].to_bits()])
            .collect::<Vec<_>>()
    };
    assert_eq!(pos(&x), pos(&y), "positions after the resume");
    assert_eq!(
        bits(&x.state.particles.u),
        bits(&y.state.particles.u),
        "u after the resume"
    );

    let resolve = |args: &[&str]| {
        let mut all = vec!["gsph", "run", "blob"];
        all.extend_from_slice(args);
        let Command::Run(a) = Cli::try_parse_from(all).unwrap().command;
        a.params().resolve().map_err(|e| e.key)
    };
    let r = resolve(&[]).unwrap();
    assert_eq!(
        (r.dim, r.resolution, r.t_end),
        (
            2,
            gsph_cli::params::Resolution::Particles(256),
            8.0 * blob.tau_cc()
        )
    );
    assert_eq!(resolve(&["--nx", "20"]).err(), Some("nx"));
    assert_eq!(resolve(&["--n", "8"]).err(), Some("n"));
    assert_eq!(resolve(&["--dim", "3"]).err(), Some("dim"));
}
