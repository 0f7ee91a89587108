//! Solve an LCP stored as JSON and print one JSON line with the result.
//!
//! ```text
//! cargo run --release --example lcp_solve -- [--solver lemke|pgs] [--pivot-limit N]
//!     [--max-iterations N] [--format json|siconos|fc2d] FILE
//! ```
//!
//! `--pivot-limit N` (Lemke) and `--max-iterations N` (PGS) replay a hard
//! problem with a larger budget. `--format siconos` reads an LCP of
//! Siconos's test collection (`lcp_*.dat`), `--format fc2d` a 2D frictional
//! contact problem of it (`fc2d_*.dat`), solved as this crate's frictional
//! contact LCP (`z`, `w` are then its unknowns, three per contact); files
//! ending in `.dat` default to `siconos`.
//!
//! The file is `{"M": [[row], ...], "q": [...]}` (optionally `"blocks"`;
//! PGS then runs in block mode, otherwise in scalar mode). The output has
//! `status` (`solved`, `ray_termination`, `iteration_limit`, `invalid`, or
//! `failed` for a numerical failure), `solver`, `z`, `w` (`null` unless
//! solved), `pivots` (Lemke) or `iterations` (PGS), `residual`, `seconds`
//! (the median time of one solve over repeated solves lasting at least
//! 0.2 s in total, file reading excluded) and, unless solved, `error`.
//! The exit status is 0 when solved and 1 otherwise.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use contact2d::contact::FrictionalContactLcp;
use contact2d::lcp::{
    read_fc2d_siconos, read_lcp_json, read_lcp_siconos, Lcp, LcpError, LcpSolution, LcpSolver,
    Lemke, Pgs,
};
use serde_json::{json, Value};

fn usage() -> String {
    "usage: lcp_solve [--solver lemke|pgs] [--pivot-limit N] [--max-iterations N] \
     [--format json|siconos|fc2d] FILE"
        .to_string()
}

fn print_invalid(reason: &str) -> ExitCode {
    println!("{}", json!({"status": "invalid", "error": reason}));
    ExitCode::from(1)
}

fn status_of(e: &LcpError) -> &'static str {
    match e {
        LcpError::RayTermination { .. } => "ray_termination",
        LcpError::Overflow { .. } => "overflow",
        LcpError::IterationLimit { .. } | LcpError::PivotLimit { .. } => "iteration_limit",
        LcpError::InvalidProblem { .. }
        | LcpError::InvalidParameter { .. }
        | LcpError::NonPositiveDiagonal { .. } => "invalid",
        _ => "failed",
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut solver_name = "lemke".to_string();
    let mut file = None;
    let mut pivot_limit = None;
    let mut max_iterations = None;
    let mut format: Option<String> = None;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--solver" => {
                i += 1;
                match args.get(i) {
                    Some(s) => solver_name = s.clone(),
                    None => return print_invalid(&usage()),
                }
            }
            flag @ ("--pivot-limit" | "--max-iterations" | "--format") => {
                i += 1;
                let Some(v) = args.get(i) else {
                    return print_invalid(&usage());
                };
                if flag == "--format" {
                    format = Some(v.clone());
                } else {
                    match v.parse::<usize>() {
                        Ok(n) if flag == "--pivot-limit" => pivot_limit = Some(n),
                        Ok(n) => max_iterations = Some(n),
                        Err(_) => {
                            return print_invalid(&format!("{flag} needs a count, got {v:?}"))
                        }
                    }
                }
            }
            "-h" | "--help" => {
                eprintln!("{}", usage());
                return ExitCode::SUCCESS;
            }
            other if file.is_none() => file = Some(other.to_string()),
            _ => return print_invalid(&usage()),
        }
        i += 1;
    }
    let Some(file) = file else {
        return print_invalid(&usage());
    };
    let mut solver: Box<dyn LcpSolver> = match solver_name.as_str() {
        "lemke" => Box::new(Lemke::new().with_pivot_limit(pivot_limit)),
        "pgs" => Box::new(match max_iterations {
            Some(m) => Pgs::new().with_max_iterations(m),
            None => Pgs::new(),
        }),
        other => return print_invalid(&format!("unknown solver {other:?}; {}", usage())),
    };
    if let Err(e) = solver.check_settings() {
        return print_invalid(&e.to_string());
    }
    let format = format.unwrap_or_else(|| {
        if file.ends_with(".dat") {
            "siconos"
        } else {
            "json"
        }
        .to_string()
    });
    if !matches!(format.as_str(), "json" | "siconos" | "fc2d") {
        return print_invalid(&format!(
            "unknown format {format:?} (json, siconos or fc2d); {}",
            usage()
        ));
    }
    let read = |f: std::fs::File| -> Result<Lcp, LcpError> {
        let f = std::io::BufReader::new(f);
        match format.as_str() {
            "siconos" => read_lcp_siconos(f),
            "fc2d" => {
                let p = read_fc2d_siconos(f)?;
                let (w, q) = p.normal_tangential();
                Ok(FrictionalContactLcp::new(w.as_ref(), q.as_ref(), &p.mu)?
                    .lcp()
                    .clone())
            }
            _ => read_lcp_json(f),
        }
    };
    let lcp: Lcp = match std::fs::File::open(&file)
        .map_err(|e| format!("{file}: {e}"))
        .and_then(|f| read(f).map_err(|e| e.to_string()))
    {
        Ok(l) => l,
        Err(e) => return print_invalid(&e),
    };

    // Solve once for the result, then repeat for the timing.
    let mut sol = LcpSolution::new();
    let start = Instant::now();
    let result = solver.solve_into(&lcp, &mut sol, false);
    let mut times = vec![start.elapsed()];
    let mut total = times[0];
    while total < Duration::from_millis(200) {
        let t = Instant::now();
        let _ = solver.solve_into(&lcp, &mut sol, false);
        let dt = t.elapsed();
        times.push(dt);
        total += dt;
    }
    times.sort();
    let seconds = times[times.len() / 2].as_secs_f64();

    let count_key = if solver.name() == "pgs" {
        "iterations"
    } else {
        "pivots"
    };
    let mut out = serde_json::Map::new();
    let code = match &result {
        Ok(()) => {
            out.insert("status".into(), json!("solved"));
            out.insert("solver".into(), json!(solver.name()));
            out.insert("z".into(), json!(sol.z()));
            out.insert("w".into(), json!(sol.w()));
            let count = if count_key == "pivots" {
                sol.pivots()
            } else {
                sol.iterations()
            };
            out.insert(count_key.into(), json!(count));
            out.insert("residual".into(), json!(sol.residual()));
            ExitCode::SUCCESS
        }
        Err(e) => {
            out.insert("status".into(), json!(status_of(e)));
            out.insert("solver".into(), json!(solver.name()));
            out.insert("z".into(), Value::Null);
            out.insert("w".into(), Value::Null);
            let (count, residual) = match e {
                LcpError::RayTermination { pivots } => (Some(*pivots), None),
                LcpError::PivotLimit { pivots, residual } => (Some(*pivots), Some(*residual)),
                LcpError::IterationLimit {
                    iterations,
                    residual,
                } => (Some(*iterations), Some(*residual)),
                LcpError::SingularBasis { pivots, residual } => (Some(*pivots), Some(*residual)),
                LcpError::Unverified { residual, .. } => (None, Some(*residual)),
                _ => (None, None),
            };
            out.insert(count_key.into(), json!(count));
            out.insert("residual".into(), json!(residual));
            out.insert("error".into(), json!(e.to_string()));
            ExitCode::from(1)
        }
    };
    out.insert("seconds".into(), json!(seconds));
    println!("{}", Value::Object(out));
    code
}
